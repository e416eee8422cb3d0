# The servo controller (PID force law, supervisor) arrives with the plant/controller issue.
# The folder exists now so the layout of the design card stands from the first commit.

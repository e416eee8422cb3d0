// Test oracle: a reference implementation of the rate and dynamics analysis, by Taylor ("Jet", jet.hpp)
// arithmetic through the library's closed-form position chain: no hand-derived derivative appears in it. It is
// kept, as MuJoCo keeps its old implementations, to check the fast analytic path (mechanism.hpp) in tests; it is
// not library API. About 3x slower; not for the servo loop. Same contracts as the functions of the same name in
// mechanism.hpp.
#pragma once

#include "loadersim/kinematics/mechanism.hpp"

namespace loadersim::oracle {

Status jacobians(const Mechanism& model, MechanismData& data, const Vector2& s) noexcept;
Status motion(const Mechanism& model, MechanismData& data, const Vector2& s, const Vector2& s_dot,
              const Vector2& s_ddot) noexcept;
Status inverse_dynamics(const Mechanism& model, MechanismData& data, const Vector2& s, const Vector2& s_dot,
                        const Vector2& s_ddot) noexcept;

}  // namespace loadersim::oracle

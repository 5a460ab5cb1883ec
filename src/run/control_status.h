#pragma once
// What fix rheo/control's status output (f_2[4], docs/control.md) means for a point: a run
// still under control, a flow that arrested (done, flagged), or a target the controller
// cannot hold (the point fails with this reason).
#include <string>

namespace rheo {

enum class ControlStatus { running = 0, arrested = 1, rate_cap = 2, phi_bound = 3 };

// From the fix's number (rounded); an unknown number reads as running.
ControlStatus control_status_from(double value);
// "running", "arrested", "unreachable", "phi_out_of_bounds" (control.json's "status").
const char* to_string(ControlStatus status);
// The failure reason of a status that fails the point; empty for running and arrested.
std::string control_failure_reason(ControlStatus status, double shear_rate,
                                   double volume_fraction);

}  // namespace rheo

#pragma once
// Exit statuses of `rheo-campaign worker` that the runner tells apart (besides 0, done,
// and any other failure).
namespace rheo {

// The packing's largest overlap stayed above the bound (creation.json).
constexpr int kWorkerCreationFailed = 3;
// A stop signal ended the point early; restart.<step> holds its state when the shear run
// had begun (stop.json says which), and a rerun continues from it.
constexpr int kWorkerInterrupted = 4;
// fix rheo/control ended the shear run because its target cannot be held: the stress needs
// a rate above the cap, or the pressure a volume fraction out of bounds (control.json).
constexpr int kWorkerControlFailed = 5;

}  // namespace rheo

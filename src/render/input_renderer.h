#pragma once
// LAMMPS inputs from templates (templates/in.create or in.approach, templates/in.run and
// in.resume): every {{name}} is
// replaced by a validated number of the point's LammpsSettings, never by user text.
#include <map>
#include <string>

#include "render/point_folder.h"
#include "spec/dimensionless_point.h"
#include "spec/lammps_settings.h"

namespace rheo {

// Strain between two restart files of the shear run unless the runner says otherwise.
inline constexpr double kDefaultRestartEveryStrain = 2.0;

// Placeholder name -> text. Reals as %.6g (the seed's precision: 14.6381), integers in
// full. Two generated lines, create_dump_command and run_dump_command, hold the dump
// commands when point.dump_every > 0 and are empty otherwise.
std::map<std::string, std::string> template_values(const LammpsSettings& settings,
                                                   const DimensionlessPoint& point);

// Replaces every {{name}}. Throws std::runtime_error naming the line if a placeholder has
// no value, is unterminated, or its value is neither a plain number nor (for the
// generated lines) one of the fixed command forms.
std::string render_template(const std::string& text,
                            const std::map<std::string, std::string>& values);

// Steps between restart files for a strain interval: a multiple of thermo_every (so that
// a thermo row follows every restart file, which tells a complete file from one cut by a
// kill); 0 (no restart files) when the interval is not positive or not below the run.
std::int64_t restart_every_steps(const LammpsSettings& settings, double strain_interval);

// render_point_inputs with restart files every restart_every_strain of the shear run
// ({{restart_command}}: "restart N restart.*", or empty).
void render_point_inputs(const std::string& template_dir, const LammpsSettings& settings,
                         const DimensionlessPoint& point, const std::string& out_dir,
                         double restart_every_strain);
// template_dir/in.resume into out_dir: continues the shear run from restart.resume,
// written at restart_step, up to run_steps ({{resume_upto_step}}). A target-error point
// killed in a chunk past run_steps runs one thermo interval past the restart step instead
// (`run N upto` refuses a step in the past), and the worker continues its chunks.
void render_resume_input(const std::string& template_dir, const LammpsSettings& settings,
                         const DimensionlessPoint& point, const std::string& out_dir,
                         double restart_every_strain, std::int64_t restart_step);

// Renders template_dir/in.create (in.approach for a continued point: settings.continued)
// and template_dir/in.run into out_dir (created if missing). Throws std::runtime_error
// when a template cannot be read or a file written.
void render_point_inputs(const std::string& template_dir, const LammpsSettings& settings,
                         const DimensionlessPoint& point, const std::string& out_dir);

}  // namespace rheo

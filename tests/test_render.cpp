// Rendering templates/in.create and templates/in.run. For the seed point the commands must
// be the seed paper's scripts (Ness 2022), up to the documented changes.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "render/input_renderer.h"
#include "spec/campaign_spec.h"
#include "spec/lammps_mapping.h"

namespace rheo {
namespace {

// The seed paper's scripts, verbatim (tabs and all).
const char* kSeedCreate = R"(# SETTINGS
atom_style sphere
comm_modify mode single vel yes

# GENERATE A CUBIC, PERIODIC SIMULATION BOX
boundary p p p
region reg prism 0 14.6381 0 14.6381 0 14.6381 0 0 0 units box
create_box 2 reg

# GENERATE THE PARTICLES AND SPECIFY THEIR SIZE
create_atoms 1 random 100 123456 NULL
create_atoms 2 random 100 123457 NULL
set type 1 diameter 2.8
set type 2 diameter 2
set type 1 density 1
set type 2 density 1

# SPECIFY THE PARTICLE-PARTICLE INTERACTION
pair_style granular
pair_coeff * * hooke 10000 0 tangential linear_history 7000 0 0.1

# SPECIFY THE OUTPUTS
thermo 10000
dump	id all custom 10000 create.dump id x y z radius
log create.log

# SPECIFY THE TIMESTEP, THE INTEGRATION SCHEME AND RUN
timestep 0.0001
fix 1 all nve/sphere
fix     2 all viscous 1.88 scale 1 1.4
run 1000000

# WRITE AN OUTPUT FILE
write_data data.file
)";

const char* kSeedRun = R"(# SETTINGS
atom_style	sphere
comm_modify	mode single vel yes
newton off

# READ THE PARTICLE CONFIGURATION
read_data data.file

# SPECIFY THE PARTICLE-PARTICLE INTERACTION
pair_style hybrid/overlay granular lubricate/bmpoly 0.1 1 1 0.001 0.05 1 0
pair_coeff * * granular hooke 10000 0 tangential linear_history 7000 0 0.1
pair_coeff * * lubricate/bmpoly

# DO THE STRESS CALC
compute		str all pressure NULL pair

# SPECIFY THE OUTPUTS
thermo_style custom time c_str[1] c_str[2] c_str[3] c_str[4] c_str[5] c_str[6]
thermo 10000
dump	id all custom 10000 run.dump id x y z radius
log run.log

# SPECIFY THE TIMESTEP, THE INTEGRATION SCHEME AND RUN
timestep	0.0001
fix		1 all nve/sphere
fix 2 all deform 1 xy erate 0.001 remap v
run 30000000
)";

// The LAMMPS commands of a script: no comments or blank lines, whitespace collapsed.
std::vector<std::string> commands(const std::string& script) {
  std::vector<std::string> result;
  std::istringstream lines(script);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream words(line.substr(0, line.find('#')));
    std::string word, command;
    while (words >> word) command += (command.empty() ? "" : " ") + word;
    if (!command.empty()) result.push_back(command);
  }
  return result;
}

void replace_command(std::vector<std::string>& script, const std::string& from,
                     const std::vector<std::string>& to) {
  for (auto it = script.begin(); it != script.end(); ++it) {
    if (*it == from) {
      it = script.erase(it);
      script.insert(it, to.begin(), to.end());
      return;
    }
  }
  ADD_FAILURE() << "seed script has no line " << from;
}

std::string read(const std::filesystem::path& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

DimensionlessPoint seed_point() {
  return load_campaign_spec(RHEO_SOURCE_DIR "/campaigns/seed.json").points().at(0);
}

std::filesystem::path fresh_dir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / name;
  std::filesystem::remove_all(dir);
  return dir;
}

struct Rendered {
  std::string create;
  std::string run;
};

Rendered render(const DimensionlessPoint& point, const std::string& name) {
  const auto dir = fresh_dir(name);
  render_point_inputs(RHEO_SOURCE_DIR "/templates", map_to_lammps(point), point,
                      dir.string());
  return {read(dir / "in.create"), read(dir / "in.run")};
}

TEST(Render, SeedPointGivesTheSeedScripts) {
  const Rendered out = render(seed_point(), "seed");

  std::vector<std::string> create = commands(kSeedCreate);
  // The seed printed 6 pi eta_f a = 1.88496 to 3 figures as 1.88; we print %.6g.
  replace_command(create, "fix 2 all viscous 1.88 scale 1 1.4",
                  {"fix 2 all viscous 1.88496 scale 1 1.4"});
  // The worker opens the log before the first command; the script appends to it.
  replace_command(create, "log create.log", {"log create.log append"});
  EXPECT_EQ(commands(out.create), create) << out.create;

  std::vector<std::string> run = commands(kSeedRun);
  // Documented changes: a step column for the parser, contact statistics, flushed and
  // unnormalised thermo output.
  replace_command(run, "compute str all pressure NULL pair",
                  {"compute str all pressure NULL pair",
                   "compute contacts all pair lubricate/bmpoly"});
  replace_command(run,
                  "thermo_style custom time c_str[1] c_str[2] c_str[3] c_str[4] c_str[5] "
                  "c_str[6]",
                  {"thermo_style custom step time c_str[1] c_str[2] c_str[3] c_str[4] "
                   "c_str[5] c_str[6] c_contacts[1] c_contacts[2]"});
  replace_command(run, "thermo 10000", {"thermo 10000", "thermo_modify flush yes norm no"});
  replace_command(run, "log run.log", {"log run.log append"});
  // Restart files every 2 strain units (2 / (1e-4 * 1e-3) steps), for resuming a killed run.
  replace_command(run, "fix 2 all deform 1 xy erate 0.001 remap v",
                  {"fix 2 all deform 1 xy erate 0.001 remap v", "restart 20000000 restart.*"});
  EXPECT_EQ(commands(out.run), run) << out.run;
}

TEST(Render, SeedNumbersLineByLine) {
  const Rendered out = render(seed_point(), "seed_lines");
  const auto create = commands(out.create);
  const auto run = commands(out.run);
  const auto has = [](const std::vector<std::string>& script, const std::string& line) {
    return std::find(script.begin(), script.end(), line) != script.end();
  };
  for (const char* line : {"region reg prism 0 14.6381 0 14.6381 0 14.6381 0 0 0 units box",
                           "create_atoms 1 random 100 123456 NULL",
                           "create_atoms 2 random 100 123457 NULL",
                           "set type 1 diameter 2.8", "set type 2 diameter 2",
                           "pair_coeff * * hooke 10000 0 tangential linear_history 7000 0 0.1",
                           "timestep 0.0001", "fix 2 all viscous 1.88496 scale 1 1.4",
                           "run 1000000", "log create.log append", "write_data data.file"}) {
    EXPECT_TRUE(has(create, line)) << line;
  }
  for (const char* line :
       {"pair_style hybrid/overlay granular lubricate/bmpoly 0.1 1 1 0.001 0.05 1 0",
        "pair_coeff * * granular hooke 10000 0 tangential linear_history 7000 0 0.1",
        "compute str all pressure NULL pair", "newton off",
        "comm_modify mode single vel yes", "timestep 0.0001",
        "fix 2 all deform 1 xy erate 0.001 remap v", "run 30000000", "log run.log append",
        "read_data data.file"}) {
    EXPECT_TRUE(has(run, line)) << line;
  }
}

TEST(Render, NoDumpWhenDumpEveryIsZero) {
  DimensionlessPoint point = seed_point();
  point.dump_every = 0;
  const Rendered out = render(point, "no_dump");
  for (const auto& line : commands(out.create)) EXPECT_NE(line.rfind("dump", 0), 0u) << line;
  for (const auto& line : commands(out.run)) EXPECT_NE(line.rfind("dump", 0), 0u) << line;
  // Everything else is unchanged: the seed commands minus the two dump lines.
  EXPECT_EQ(commands(out.create).size(), commands(kSeedCreate).size() - 1);
  // + flush, restart, contacts compute
  EXPECT_EQ(commands(out.run).size(), commands(kSeedRun).size() - 1 + 3);
}

TEST(Render, TemplateValuesAreNumbers) {
  const DimensionlessPoint point = seed_point();
  const auto values = template_values(map_to_lammps(point), point);
  EXPECT_EQ(values.at("box_length"), "14.6381");
  EXPECT_EQ(values.at("drag_coefficient"), "1.88496");
  EXPECT_EQ(values.at("run_steps"), "30000000");  // integers in full, never 3e+07
  EXPECT_EQ(values.at("create_steps"), "1000000");
  EXPECT_EQ(values.at("seed_small"), "123457");
  EXPECT_EQ(values.at("timestep"), "0.0001");
  EXPECT_EQ(values.at("run_dump_command"), "dump id all custom 10000 run.dump id x y z radius");
}

TEST(Render, UnknownPlaceholderThrows) {
  const std::map<std::string, std::string> values = {{"a", "1"}};
  EXPECT_EQ(render_template("x {{a}} y\n", values), "x 1 y\n");
  EXPECT_THROW(render_template("ok {{a}}\nrun {{b}}\n", values), std::runtime_error);
  try {
    render_template("ok {{a}}\nrun {{b}}\n", values);
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "template line 2: unknown placeholder {{b}}");
  }
  EXPECT_THROW(render_template("run {{a\n}}", values), std::runtime_error);  // unterminated
}

TEST(Render, NonNumericValueThrows) {
  for (const char* bad : {"1; shell", "nan", "inf", "", " 1", "1e", "$(x)", "0x10"}) {
    EXPECT_THROW(render_template("run {{a}}\n", {{"a", bad}}), std::runtime_error) << bad;
  }
  for (const char* good : {"1", "-0.5", "1e-05", "2.5E+10", "14.6381"}) {
    EXPECT_EQ(render_template("{{a}}", {{"a", good}}), good);
  }
  // Generated lines accept only their fixed forms.
  EXPECT_THROW(render_template("{{run_dump_command}}",
                               {{"run_dump_command", "shell rm -rf /"}}),
               std::runtime_error);
  EXPECT_EQ(render_template("{{run_dump_command}}", {{"run_dump_command", ""}}), "");
}

TEST(Render, MissingTemplateDirectoryThrows) {
  const DimensionlessPoint point = seed_point();
  EXPECT_THROW(render_point_inputs(RHEO_SOURCE_DIR "/no_such_templates", map_to_lammps(point),
                                   point, fresh_dir("missing").string()),
               std::runtime_error);
}

TEST(Render, EveryDemoPointRenders) {
  const auto points = load_campaign_spec(RHEO_SOURCE_DIR "/campaigns/demo.json").points();
  ASSERT_EQ(points.size(), 3u);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Rendered out = render(points[i], "demo" + std::to_string(i));
    EXPECT_EQ(out.create.find("{{"), std::string::npos);
    EXPECT_EQ(out.run.find("{{"), std::string::npos);
    const auto run = commands(out.run);
    const LammpsSettings s = map_to_lammps(points[i]);
    EXPECT_NE(std::find(run.begin(), run.end(),
                        fmt::format("pair_style hybrid/overlay granular lubricate/bmpoly {:g} 1 1 "
                                    "{:g} {:g} 1 0",
                                    s.fluid_viscosity, s.h_min, s.h_cut)),
              run.end())
        << out.run;
    EXPECT_NE(std::find(run.begin(), run.end(),
                        fmt::format("fix 2 all deform 1 xy erate {:g} remap v", s.shear_rate)),
              run.end());
  }
}

}  // namespace
}  // namespace rheo

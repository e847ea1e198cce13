// load_case(): values and defaults of valid cases, and the exact message of each kind of mistake.
// Every mistake has its own file in data/, named after it, with a comment saying what is wrong.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "config/case_config.hpp"
#include "core/error.hpp"

namespace ember::config {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const fs::path data_dir = fs::path(EMBER_SOURCE_DIR) / "tests/unit/config/data";

std::string data(const std::string& name) { return (data_dir / name).string(); }

// The message load_case() throws for `file`, or "no error".
std::string error_of(const fs::path& file) {
  try {
    load_case(file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// `problem` is the message after "<file>:".
void expect_error(const std::string& name, const std::string& problem) {
  EXPECT_EQ(error_of(data(name)), data(name) + ":" + problem);
}

TEST(ConfigLoad, MinimalCaseTakesEveryDefault) {
  const CaseConfig c = load_case(data("min.yaml"));
  EXPECT_EQ(c.file, data_dir / "min.yaml");
  EXPECT_EQ(c.name, "minimal");
  EXPECT_EQ(c.dimension, 2);
  EXPECT_EQ(c.mesh.file, data_dir / "bed.geo");
  EXPECT_TRUE(c.mesh.parameters.empty());
  ASSERT_EQ(c.walls.size(), 1u);
  EXPECT_EQ(c.walls[0].patch, "walls");
  EXPECT_TRUE(c.walls[0].adiabatic);
  EXPECT_EQ(c.walls[0].oscillation_frequency, 0.0);
  EXPECT_EQ(c.gravity[0], 0.0);
  EXPECT_EQ(c.gravity[1], -9.81);
  EXPECT_EQ(c.particles.diameter, 1.0e-3);
  EXPECT_EQ(c.particles.density, 2600.0);
  EXPECT_EQ(c.particles.conductivity, 0.77);
  EXPECT_EQ(c.particles.heat_capacity, 800.0);
  EXPECT_EQ(c.particles.initial_temperature, 273.0);
  EXPECT_EQ(c.contact.model, "linear_spring_dashpot");
  EXPECT_EQ(c.contact.normal_stiffness, 1.0e4);
  EXPECT_DOUBLE_EQ(c.contact.tangential_stiffness_ratio, 2.0 / 7.0);
  EXPECT_EQ(c.contact.restitution, 0.9);
  EXPECT_EQ(c.contact.sliding_friction, 0.3);
  EXPECT_EQ(c.contact.rolling_friction, 0.0);
  EXPECT_EQ(c.contact.rolling_damping_ratio, 0.3);
  EXPECT_EQ(c.contact.wall_conductivity, 0.77);  // = particles.conductivity
  EXPECT_EQ(c.dem.time_step, 5.0e-6);
  EXPECT_DOUBLE_EQ(c.dem.skin, 0.25e-3);       // 0.25 d
  EXPECT_DOUBLE_EQ(c.dem.cell_size, 1.25e-3);  // d + skin
  ASSERT_TRUE(c.fill.has_value());
  EXPECT_EQ(c.fill->count, 100);
  EXPECT_EQ(c.fill->region_min[1], 0.12);
  EXPECT_EQ(c.fill->region_max[0], 0.15);
  EXPECT_EQ(c.fill->seed, 1u);
  EXPECT_EQ(c.fill->settle_kinetic_energy, 1.0e-10);
  EXPECT_EQ(c.fill->max_time, 3.0);
  EXPECT_TRUE(c.restart.read.empty());
  EXPECT_TRUE(c.restart.write.empty());
  EXPECT_EQ(c.run.end_time, 0.0);
  EXPECT_EQ(c.output.particles_interval, 0.0);
}

TEST(ConfigLoad, FullCaseReadsEveryKey) {
  const CaseConfig c = load_case(data("full.yaml"));
  EXPECT_EQ(c.name, "quick");
  EXPECT_EQ(c.mesh.parameters.at("tube_y"), 0.08);
  EXPECT_EQ(c.mesh.parameters.at("width"), 0.15);
  ASSERT_EQ(c.walls.size(), 2u);
  EXPECT_TRUE(c.walls[0].adiabatic);
  EXPECT_EQ(c.walls[1].patch, "tube");
  EXPECT_FALSE(c.walls[1].adiabatic);
  EXPECT_EQ(c.walls[1].temperature, 373.0);
  EXPECT_EQ(c.walls[1].oscillation_amplitude[1], 0.002);
  EXPECT_EQ(c.walls[1].oscillation_frequency, 50.0);
  EXPECT_EQ(c.gravity[1], -9.8);
  EXPECT_EQ(c.contact.tangential_stiffness_ratio, 0.25);
  EXPECT_EQ(c.contact.rolling_friction, 5.0e-5);
  EXPECT_EQ(c.contact.rolling_damping_ratio, 0.2);
  EXPECT_EQ(c.contact.wall_conductivity, 1.5);
  EXPECT_EQ(c.dem.skin, 3.0e-4);
  EXPECT_EQ(c.dem.cell_size, 1.5e-3);
  ASSERT_TRUE(c.fill.has_value());
  EXPECT_EQ(c.fill->count, 17100);
  EXPECT_EQ(c.fill->seed, 7u);
  EXPECT_EQ(c.restart.write, "packed.h5");  // stays relative: it goes in the output folder
  EXPECT_EQ(c.run.end_time, 20.0);
  EXPECT_EQ(c.output.particles_interval, 0.01);
}

TEST(ConfigLoad, RestartPathsAreRelativeToTheCaseFolder) {
  const CaseConfig c = load_case(data("restart.yaml"));
  EXPECT_FALSE(c.fill.has_value());
  EXPECT_EQ(c.restart.read, data_dir / "packed.h5");
  EXPECT_EQ(c.mesh.file, data_dir / "bed.geo");  // "./sub/../bed.geo", normalised
  EXPECT_EQ(c.run.end_time, 1.5);
}

TEST(ConfigLoad, RelativeCasePathWorksFromAnyFolderAndIsQuotedAsGiven) {
  const fs::path before = fs::current_path();
  fs::current_path(data_dir.parent_path());
  const CaseConfig c = load_case("data/min.yaml");
  const std::string message = error_of("data/negative_diameter.yaml");
  fs::current_path(before);
  EXPECT_EQ(c.file, data_dir / "min.yaml");
  EXPECT_EQ(c.mesh.file, data_dir / "bed.geo");
  EXPECT_EQ(message,
            "data/negative_diameter.yaml:8: particles.diameter: value -0.001 is out of range; "
            "allowed: > 0");
}

TEST(ConfigLoad, ResolvedYamlLoadsBackToTheSameCase) {
  const CaseConfig a = load_case(data("full.yaml"));
  const std::string text = resolved_yaml(a);
  const fs::path file = fs::temp_directory_path() / "ember_test_config_resolved.yaml";
  std::ofstream(file) << text;
  const CaseConfig b = load_case(file);
  fs::remove(file);
  EXPECT_EQ(resolved_yaml(b), text);
  EXPECT_EQ(b.mesh.file, a.mesh.file);
  EXPECT_EQ(b.mesh.parameters, a.mesh.parameters);
  ASSERT_EQ(b.walls.size(), 2u);
  EXPECT_EQ(b.walls[1].temperature, 373.0);
  EXPECT_EQ(b.walls[1].oscillation_amplitude[1], 0.002);
  EXPECT_EQ(b.contact.wall_conductivity, a.contact.wall_conductivity);
  EXPECT_EQ(b.fill->seed, a.fill->seed);
  EXPECT_EQ(b.restart.write, a.restart.write);
}

// Found by fuzzing (tests/fuzz/fuzz_case_loader.cpp): resolved_yaml wrote every gas boundary
// key for every type (pressure for an inlet, velocity for a wall, ...), which load_case then
// refused, so a checkpoint of a case with gas could not be resumed.
TEST(ConfigLoad, ResolvedYamlOfGasBoundariesLoadsBack) {
  const CaseConfig a = load_case(data("gas_boundaries.yaml"));
  const std::string text = resolved_yaml(a);
  const fs::path file = fs::temp_directory_path() / "ember_test_config_resolved_gas.yaml";
  std::ofstream(file) << text;
  const CaseConfig b = load_case(file);
  fs::remove(file);
  EXPECT_EQ(resolved_yaml(b), text);
  ASSERT_TRUE(b.gas.has_value());
  ASSERT_EQ(b.gas->boundaries.size(), 5u);
  // The values given in gas_boundaries.yaml.
  EXPECT_EQ(b.gas->boundaries[0].velocity[1], 1.2);
  EXPECT_EQ(b.gas->boundaries[1].pressure, 10.0);
  EXPECT_EQ(b.gas->boundaries[3].temperature, 373.0);
  EXPECT_EQ(text.find("pressure: 0"), std::string::npos) << text;  // only the outlet's
}

TEST(ConfigLoad, ResolvedYamlWritesTheDefaults) {
  const std::string text = resolved_yaml(load_case(data("min.yaml")));
  EXPECT_NE(text.find("dimension: 2\n"), std::string::npos) << text;
  EXPECT_NE(text.find("gravity: [0, -9.81]\n"), std::string::npos) << text;
  EXPECT_NE(text.find("thermal: adiabatic\n"), std::string::npos) << text;
  EXPECT_NE(text.find("cell_size: 0.00125\n"), std::string::npos) << text;
  EXPECT_NE(text.find("seed: 1\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("\n    temperature:"), std::string::npos) << text;  // adiabatic: none
  EXPECT_EQ(text.find("restart:"), std::string::npos) << text;            // not given
  EXPECT_EQ(text.find("oscillation:"), std::string::npos) << text;        // not given
}

// --- Mistakes: one file each -----------------------------------------------------------------

// A misspelt key gets the nearest valid name.
TEST(ConfigErrors, MisspeltKey) {
  expect_error("misspelt_key.yaml",
               "8: particles: unknown key 'diamter'; did you mean 'diameter'?");
}

// An unknown key with no near name gets the list of allowed keys.
TEST(ConfigErrors, UnknownKeyWithoutNearName) {
  expect_error(
      "unknown_key.yaml",
      "17: unknown key 'foo'; allowed keys: name, dimension, mesh, walls, gravity, "
      "particles, contact, dem, fill, restart, run, output, checkpoint, gas, coupling, tube");
}

// A required key left out: the line is the parent map's.
TEST(ConfigErrors, MissingRequiredKey) {
  expect_error("missing_key.yaml",
               "7: particles: missing required key 'diameter' (particle diameter [m])");
}

// A required top-level key left out: the line is the top-level map's (its first key).
TEST(ConfigErrors, MissingTopLevelKey) {
  expect_error("missing_name.yaml",
               "2: missing required key 'name' (case name, used in output file names)");
}

// A word where a number goes.
TEST(ConfigErrors, WrongTypeNumber) {
  expect_error("wrong_type_number.yaml", "9: particles.density: expected a number, got 'abc'");
}

// A quoted number is a string, not a number.
TEST(ConfigErrors, QuotedNumber) {
  expect_error("quoted_number.yaml",
               "8: particles.diameter: expected a number, got '1e-3' (quoted, so a string)");
}

// Three components where a list of 2 numbers goes.
TEST(ConfigErrors, WrongTypeVec2) {
  expect_error("wrong_type_vec2.yaml",
               "17: gravity: expected a list of 2 numbers, got '[0, -9.81, 0]'");
}

// 1.5 where an integer goes.
TEST(ConfigErrors, IntegerGivenFraction) {
  expect_error("integer_fraction.yaml", "20: fill.count: expected an integer, got '1.5'");
}

// A YAML 1.1 boolean (yes) where a choice goes: not converted, just an unknown value.
TEST(ConfigErrors, BooleanWordForChoice) {
  expect_error("enum_bool.yaml",
               "7: walls[0].thermal: unknown value 'yes'; allowed: adiabatic, fixed");
}

// A negative diameter.
TEST(ConfigErrors, NegativeDiameter) {
  expect_error("negative_diameter.yaml",
               "8: particles.diameter: value -0.001 is out of range; allowed: > 0");
}

// A restitution above 1.
TEST(ConfigErrors, RestitutionAboveOne) {
  expect_error("restitution_high.yaml",
               "15: contact.restitution: value 1.5 is out of range; allowed: (0, 1]");
}

// An integer below its minimum.
TEST(ConfigErrors, CountZero) {
  expect_error("count_zero.yaml", "20: fill.count: value 0 is out of range; allowed: >= 1");
}

// A contact model that is not registered.
TEST(ConfigErrors, UnknownEnumValue) {
  expect_error("unknown_model.yaml",
               "14: contact.model: unknown value 'hertz'; allowed: linear_spring_dashpot");
}

// A 3D case, which is not built yet.
TEST(ConfigErrors, DimensionThree) {
  expect_error("dimension_3.yaml", "3: dimension: 3D is not built yet; allowed: 2");
}

// Both fill and restart.read.
TEST(ConfigErrors, FillAndRestartBothGiven) {
  EXPECT_EQ(error_of(data("fill_and_restart.yaml")),
            data("fill_and_restart.yaml") +
                ": give exactly one of 'fill' (build a new bed) and 'restart.read' (start from a "
                "packed bed)");
}

// Neither fill nor restart.read (restart.write alone does not count).
TEST(ConfigErrors, NeitherFillNorRestartGiven) {
  EXPECT_EQ(error_of(data("neither_fill_nor_restart.yaml")),
            data("neither_fill_nor_restart.yaml") +
                ": give exactly one of 'fill' (build a new bed) and 'restart.read' (start from a "
                "packed bed)");
}

// An insertion box whose min x is above its max x.
TEST(ConfigErrors, RegionMinNotBelowMax) {
  expect_error("region_inverted.yaml",
               "21: fill.region: min must be less than max in each component; got min [0.2, "
               "0.12], max [0.15, 0.7]");
}

// A temperature on an adiabatic wall.
TEST(ConfigErrors, TemperatureWithAdiabatic) {
  expect_error("temperature_adiabatic.yaml",
               "7: walls[0].temperature: not allowed with thermal: adiabatic; remove it or set "
               "thermal: fixed");
}

// A fixed-temperature wall without its temperature.
TEST(ConfigErrors, FixedWithoutTemperature) {
  expect_error("fixed_no_temperature.yaml",
               "6: walls[0]: missing required key 'temperature' (wall temperature [K]), needed "
               "with thermal: fixed");
}

// The same patch listed twice.
TEST(ConfigErrors, DuplicateWallPatch) {
  expect_error("duplicate_patch.yaml",
               "8: walls[2].patch: patch 'walls' is listed twice (also in walls[0])");
}

// A mesh file that does not exist: named by its absolute path.
TEST(ConfigErrors, MeshFileMissing) {
  expect_error("mesh_missing.yaml",
               "4: mesh.file: file '" + data("missing.geo") + "' does not exist");
}

// A mesh file of a type that cannot be read.
TEST(ConfigErrors, MeshExtensionWrong) {
  expect_error("mesh_extension.yaml",
               "4: mesh.file: unsupported file type 'bed.stl'; allowed extensions: .geo, .msh");
}

// Not valid YAML.
TEST(ConfigErrors, NotYaml) {
  expect_error("not_yaml.yaml", "21: YAML syntax error: illegal flow end");
}

// A case file that does not exist.
TEST(ConfigErrors, FileDoesNotExist) {
  EXPECT_EQ(error_of(data("no_such_case.yaml")),
            data("no_such_case.yaml") + ": cannot read case file: no such file");
}

// An empty file.
TEST(ConfigErrors, EmptyFile) {
  EXPECT_EQ(error_of(data("empty.yaml")), data("empty.yaml") + ": case file is empty");
}

// An empty list of walls.
TEST(ConfigErrors, EmptyWallList) {
  expect_error("empty_walls.yaml", "5: walls: expected at least 1 item, got an empty list");
}

// A wall given as a bare name instead of a map.
TEST(ConfigErrors, WallNotMap) {
  expect_error("wall_not_map.yaml", "6: walls[0]: expected a map, got 'walls'");
}

// A section given as a number.
TEST(ConfigErrors, SectionNotMap) {
  expect_error("section_not_map.yaml", "17: dem: expected a map, got '5.0e-6'");
}

// A cell size smaller than diameter + skin.
TEST(ConfigErrors, CellSizeBelowDiameterPlusSkin) {
  expect_error("cell_size_small.yaml",
               "19: dem.cell_size: value 0.001 is smaller than particles.diameter + dem.skin = "
               "0.00125");
}

// The same key twice in one map (YAML parsers differ on which wins, so refuse it).
TEST(ConfigErrors, DuplicateKey) {
  expect_error("duplicate_key.yaml", "12: particles.density: key given twice (first at line 9)");
}

// A number with an explicit YAML tag.
TEST(ConfigErrors, TaggedNumber) {
  expect_error("tagged_number.yaml",
               "9: particles.density: YAML tag '!!float' is not supported; write the plain value");
}

// A Gmsh parameter that is not a number.
TEST(ConfigErrors, ParameterNotNumber) {
  expect_error("bad_parameter.yaml", "5: mesh.parameters.tube_y: expected a number, got 'high'");
}

// A checkpoint's resolved case against today's: keys an older ember did not know are additions
// (they hold their defaults), any other change is a mismatch named by its line.
TEST(ConfigLoad, ResolvedCasesDifferOnlyByAddedKeysStillMatch) {
  const std::string now = resolved_yaml(load_case(data("gas_boundaries.yaml")));
  // The same text without gas.pressure_solver: what an ember without that key wrote.
  std::string older = now;
  const auto at = older.find("  pressure_solver: ");
  ASSERT_NE(at, std::string::npos);
  older.erase(at, older.find('\n', at) + 1 - at);
  const ResolvedCaseComparison added = compare_resolved(older, now);
  EXPECT_FALSE(added.mismatch) << *added.mismatch;
  ASSERT_EQ(added.added.size(), 1u);
  EXPECT_EQ(added.added[0], "  pressure_solver: \"direct_ldlt\"");
  EXPECT_TRUE(compare_resolved(now, now).added.empty());

  // A value changed: refused, with the line, even though the key is there in both.
  std::string changed = now;
  const auto energy = changed.find("  energy: true");
  ASSERT_NE(energy, std::string::npos);
  changed.replace(energy, 14, "  energy: false");
  const ResolvedCaseComparison c = compare_resolved(changed, now);
  ASSERT_TRUE(c.mismatch);
  EXPECT_THAT(*c.mismatch, HasSubstr("checkpoint '  energy: false', case '  energy: true'"));
  // A key the checkpoint has and this case lacks is not an addition either.
  const ResolvedCaseComparison r = compare_resolved(now, older);
  ASSERT_TRUE(r.mismatch);
  EXPECT_THAT(
      *r.mismatch,
      HasSubstr("checkpoint '  pressure_solver: \"direct_ldlt\"', case '  momentum_solver: "));
}

}  // namespace
}  // namespace ember::config

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"
#include "io/hdf5_file.hpp"
#include "io/restart.hpp"
#include "io_test_support.hpp"

namespace ember::io {
namespace {

RestartInfo sample_info() {
  return {12.345678901234567, 2469135, "case1_d1mm_u1.2",
          "# case\nname: case1\nparticles:\n  diameter: 1.0e-3  # µm? no: m\n"};
}

void expect_same_bits(const std::vector<double>& a, const std::vector<double>& b,
                      const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a[i]), std::bit_cast<std::uint64_t>(b[i]))
        << what << "[" << i << "]";
  }
}

// The message read_restart gives for `path`, or "" if it does not throw.
std::string read_error(const std::filesystem::path& path) {
  try {
    (void)read_restart(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A restart written then modified with the HDF5 helper, to make each kind of bad file.
std::filesystem::path written_restart(const std::filesystem::path& folder) {
  const auto path = folder / "bed.h5";
  write_restart(path, test::sample_particles(4), sample_info());
  return path;
}

// Every stored array, the run information and the extras come back bit for bit, special
// values (signed zero, subnormal, infinity, NaN) included; loads come back as zero.
TEST(Restart, RoundTripIsBitExact) {
  const auto folder = test::fresh_folder();
  auto particles = test::sample_particles(6);
  particles.v[0][1] = -0.0;
  particles.v[1][2] = std::numeric_limits<double>::denorm_min();
  particles.omega[3] = std::numeric_limits<double>::infinity();
  particles.omega[4] = std::numeric_limits<double>::quiet_NaN();
  particles.x[0][5] = std::numeric_limits<double>::max();
  particles.force[0][0] = 1.0;  // not stored
  RestartExtras extras;
  extras.real["contacts/overlap"] = {1e-9, -2.5e-7, 1.0 / 3.0};
  extras.integer["contacts/pair/i"] = {0, 5, std::numeric_limits<std::int64_t>::max()};
  write_restart(folder / "bed.h5", particles, sample_info(), extras);

  const RestartData data = read_restart(folder / "bed.h5");
  const auto& p = data.particles;
  ASSERT_EQ(p.size(), 6u);
  EXPECT_EQ(p.id, particles.id);
  expect_same_bits(p.x[0], particles.x[0], "x");
  expect_same_bits(p.x[1], particles.x[1], "y");
  expect_same_bits(p.v[0], particles.v[0], "vx");
  expect_same_bits(p.v[1], particles.v[1], "vy");
  expect_same_bits(p.omega, particles.omega, "omega");
  expect_same_bits(p.radius, particles.radius, "radius");
  expect_same_bits(p.mass, particles.mass, "mass");
  expect_same_bits(p.inertia, particles.inertia, "inertia");
  expect_same_bits(p.heat_capacity, particles.heat_capacity, "heat_capacity");
  expect_same_bits(p.temperature, particles.temperature, "temperature");
  EXPECT_EQ(p.force[0], std::vector<double>(6, 0.0));
  EXPECT_EQ(p.heat_rate.size(), 6u);

  EXPECT_EQ(std::bit_cast<std::uint64_t>(data.info.time),
            std::bit_cast<std::uint64_t>(sample_info().time));
  EXPECT_EQ(data.info.step, sample_info().step);
  EXPECT_EQ(data.info.case_name, sample_info().case_name);
  EXPECT_EQ(data.info.case_text, sample_info().case_text);
  EXPECT_EQ(data.extras, extras);
}

// Empty texts, an empty bed and a case text beyond HDF5's 64 KiB compact attribute limit.
TEST(Restart, EmptyBedAndLongCaseText) {
  const auto folder = test::fresh_folder();
  RestartInfo info{0.0, 0, "", std::string(200'000, 'y')};
  write_restart(folder / "a.h5", dem::ParticleStore<2>{}, info);
  const RestartData data = read_restart(folder / "a.h5");
  EXPECT_EQ(data.particles.size(), 0u);
  EXPECT_EQ(data.info.case_name, "");
  EXPECT_EQ(data.info.case_text, info.case_text);
  EXPECT_TRUE(data.extras.real.empty());
}

// The file's layout is the documented one: root attributes, /particles datasets, /run.
TEST(Restart, LayoutIsTheDocumentedOne) {
  const auto folder = test::fresh_folder();
  const Hdf5File file = Hdf5File::open(written_restart(folder));
  EXPECT_EQ(file.read_string_attribute("/", "format"), "ember-restart");
  EXPECT_EQ(file.read_integer_attribute("/", "format_version"), 1);
  EXPECT_EQ(file.read_integer_attribute("/", "dimension"), 2);
  for (const char* name : {"id", "x", "y", "vx", "vy", "omega", "radius", "mass", "inertia",
                           "heat_capacity", "temperature"}) {
    EXPECT_EQ(file.array_length(std::string("/particles/") + name), 4u) << name;
  }
  EXPECT_TRUE(file.is_integer_array("/particles/id"));
  EXPECT_EQ(file.read_real_attribute("/run", "time"), sample_info().time);
  EXPECT_EQ(file.read_integer_attribute("/run", "step"), sample_info().step);
}

// A file that is not HDF5 at all names the file and passes on HDF5's reason.
TEST(Restart, GarbageFileIsNotReadable) {
  const auto folder = test::fresh_folder();
  std::ofstream(folder / "bed.h5") << std::string(4096, 'g');
  const std::string message = read_error(folder / "bed.h5");
  const std::string prefix =
      (folder / "bed.h5").string() + ": not a readable ember restart file (HDF5 error: ";
  EXPECT_EQ(message.substr(0, prefix.size()), prefix) << message;
  EXPECT_NE(message.find("signature"), std::string::npos) << message;
  EXPECT_TRUE(message.ends_with(")")) << message;
}

// A restart cut to half its size (a copy that died midway) is refused with HDF5's reason.
TEST(Restart, TruncatedFileIsNotReadable) {
  const auto folder = test::fresh_folder();
  const auto path = folder / "bed.h5";
  write_restart(path, test::sample_particles(2000), sample_info());
  std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2);
  const std::string message = read_error(path);
  const std::string prefix = path.string() + ": not a readable ember restart file (HDF5 error: ";
  EXPECT_EQ(message.substr(0, prefix.size()), prefix) << message;
  EXPECT_NE(message.find("truncated"), std::string::npos) << message;
  EXPECT_TRUE(message.ends_with(")")) << message;
}

// A missing file is named as missing.
TEST(Restart, MissingFile) {
  const auto folder = test::fresh_folder();
  EXPECT_EQ(read_error(folder / "none.h5"),
            (folder / "none.h5").string() + ": restart file not found");
}

// An HDF5 file of another kind is told apart by its format attribute.
TEST(Restart, WrongFormatAttribute) {
  const auto folder = test::fresh_folder();
  const auto path = written_restart(folder);
  Hdf5File::open(path, true).set_string_attribute("/", "format", "lethe-checkpoint");
  EXPECT_EQ(read_error(path),
            path.string() +
                ": not an ember restart file (its 'format' attribute is 'lethe-checkpoint', "
                "expected 'ember-restart')");
  {
    Hdf5File file = Hdf5File::create(path);
    file.write_array("/data", std::vector<double>{1.0});
  }
  EXPECT_EQ(read_error(path),
            path.string() + ": not an ember restart file (no 'format' attribute at the root)");
}

// A format_version this build does not know is refused, naming the versions it reads.
TEST(Restart, UnsupportedFormatVersion) {
  const auto folder = test::fresh_folder();
  const auto path = written_restart(folder);
  Hdf5File::open(path, true).set_integer_attribute("/", "format_version", 2);
  EXPECT_EQ(read_error(path), path.string() +
                                  ": restart format_version 2 is not supported (this ember "
                                  "reads format_version 1)");
}

// A restart of another dimension is refused.
TEST(Restart, WrongDimension) {
  const auto folder = test::fresh_folder();
  const auto path = written_restart(folder);
  Hdf5File::open(path, true).set_integer_attribute("/", "dimension", 3);
  EXPECT_EQ(read_error(path),
            path.string() + ": restart file is for dimension 3, this ember reads dimension 2");
}

// A missing particle dataset is named.
TEST(Restart, MissingDataset) {
  const auto folder = test::fresh_folder();
  const auto path = written_restart(folder);
  Hdf5File::open(path, true).remove("/particles/mass");
  EXPECT_EQ(read_error(path), path.string() + ": restart file has no dataset '/particles/mass'");
}

// A missing run attribute is named with its group.
TEST(Restart, MissingRunAttribute) {
  const auto folder = test::fresh_folder();
  const auto path = written_restart(folder);
  Hdf5File::open(path, true).remove("/run");
  EXPECT_EQ(read_error(path), path.string() + ": restart file has no attribute 'time' on '/run'");
}

// Particle datasets of unequal length are refused, naming both.
TEST(Restart, DatasetsOfUnequalLength) {
  const auto folder = test::fresh_folder();
  const auto path = written_restart(folder);
  {
    Hdf5File file = Hdf5File::open(path, true);
    file.remove("/particles/temperature");
    file.write_array("/particles/temperature", std::vector<double>{1.0, 2.0, 3.0});
  }
  EXPECT_EQ(read_error(path), path.string() +
                                  ": restart datasets differ in length: '/particles/id' has 4 "
                                  "entries, '/particles/temperature' has 3");
}

// A dataset of the wrong kind of number (real ids) is refused, naming it.
TEST(Restart, IdsMustBeIntegers) {
  const auto folder = test::fresh_folder();
  const auto path = written_restart(folder);
  {
    Hdf5File file = Hdf5File::open(path, true);
    file.remove("/particles/id");
    file.write_array("/particles/id", std::vector<double>{1, 2, 3, 4});
  }
  EXPECT_EQ(read_error(path), path.string() + ": dataset '/particles/id' does not hold integers");
}

// Extras may not go into the particle or run groups, nor sit at the root.
TEST(Restart, ExtraNamesAreChecked) {
  const auto folder = test::fresh_folder();
  for (const char* name : {"particles/x2", "run/t", "loose", "/contacts/a", "contacts/"}) {
    RestartExtras extras;
    extras.real[name] = {1.0};
    EXPECT_THROW(write_restart(folder / "x.h5", test::sample_particles(1), {}, extras), Error)
        << name;
  }
  EXPECT_FALSE(std::filesystem::exists(folder / "x.h5"));
}

}  // namespace
}  // namespace ember::io

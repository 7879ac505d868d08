// Mutation fuzzing of dspile's readers, in-process (tests/fuzz/fuzz_mutate.h for the mutator and the oracle;
// doc/testing.md for how to run more cases or another seed).
//
// Targets, each started from the valid inputs in the repository:
//   shellfe_input      shellfe::parse_input        shellfe/examples/*.in, the bodies of tests/shellfe/bad_input*.table
//   shellfe_quad_mesh  shellfe::read_quad_mesh     a small quad mesh (nodes, quads, nodesets, elemsets)
//   closure_setup      closure::load_setup         closure/setups/*.cfg, tests/closure/fake_triaxial.cfg
//   closure_data       closure::load_measured      data/toyoura_triaxial_49kPa_dense.csv, closure/data/*.csv
//   variable_table     vartable::parse_table, check_value   inputs/checks/*.vars
//   coupling_mesh      coupling::decode_mesh       encoded meshes of 1 and 2 plates, fields mutated
//   coupling_server    coupling::StructureServer::handle    a whole session (Hello .. Shutdown, with restart
//                                                  messages) against the mock structure, one or two messages mutated
// A reader passes a case when it returns or throws its own error type with a message; accepted input must also be
// consistent (finite coordinates, set indices in range, a decoded mesh that the DEM side can use).
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <typeinfo>

#include "closure_error.h"
#include "csv_table.h"
#include "fuzz_meshes.h"
#include "fuzz_mutate.h"
#include "measured_data.h"
#include "message.h"
#include "mock_partner.h"
#include "setup_config.h"
#include "shell_mesh.h"
#include "shellfe/input.h"
#include "shellfe/mesh.h"
#include "structure_server.h"
#include "variable_table.h"

namespace fs = std::filesystem;
namespace cpl = dspile::coupling;

namespace {

const std::string kSrc = DSPILE_SOURCE_DIR;

// A reader that runs away with memory must fail the case (std::bad_alloc), not the machine: the address space is
// bounded at 3 GB above what the process uses when the tests start.
class MemoryBound : public ::testing::Environment {
 public:
  void SetUp() override {
    long pages = 0;
    std::ifstream("/proc/self/statm") >> pages;
    rlimit r;
    getrlimit(RLIMIT_AS, &r);
    const rlim_t want = static_cast<rlim_t>(pages) * sysconf(_SC_PAGESIZE) + (rlim_t(3) << 30);
    if (r.rlim_cur == RLIM_INFINITY || r.rlim_cur > want) {
      r.rlim_cur = want;
      setrlimit(RLIMIT_AS, &r);
    }
  }
};
[[maybe_unused]] ::testing::Environment *const memory_bound = ::testing::AddGlobalTestEnvironment(new MemoryBound);

std::vector<std::string> files(const std::string &dir, const std::string &ext) {
  std::vector<std::string> out;
  for (const auto &e : fs::directory_iterator(kSrc + "/" + dir))
    if (e.path().extension() == ext) out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

// The input bodies of a bad-input table (tests/support/expect_error.py format): near-valid seeds.
std::vector<std::string> table_bodies(const std::string &path) {
  std::vector<std::string> out;
  std::string body;
  for (const auto &l : fuzz::split_lines(fuzz::read_file(path))) {
    if (l == "---\n" || l == "---") {
      out.push_back(body);
      body.clear();
    } else if (l.rfind("# name:", 0) != 0 && l.rfind("# expect:", 0) != 0) {
      body += l;
    }
  }
  if (!body.empty()) out.push_back(body);
  return out;
}

void expect_no_failures(const fuzz::Summary &s) {
  EXPECT_GT(s.cases, 0);
  EXPECT_TRUE(s.failures.empty()) << s.failures.size() << " failing case(s); first: " << s.failures.front();
}

void write(const std::string &path, const std::string &text) { std::ofstream(path, std::ios::binary) << text; }

// One case of a reader: check() runs it and looks at what it accepted; the reader's own error type E is a
// rejection, with its message (any other exception fails the case in fuzz::run).
template <class E, class Check>
fuzz::Outcome judged(Check check) {
  try {
    return check();
  } catch (const E &e) {
    return fuzz::rejected(e.what());
  }
}

// The exact type: std::runtime_error has standard subclasses (std::regex_error, std::range_error, ...) that are
// not a reader's own judgement.
template <class E>
bool exactly(const std::exception &e) {
  return typeid(e) == typeid(E);
}

}  // namespace

TEST(FuzzReaders, ShellfeInput) {
  std::vector<std::string> seeds;
  for (const auto &f : files("shellfe/examples", ".in")) seeds.push_back(fuzz::read_file(f));
  for (const char *t : {"tests/shellfe/bad_input.table", "tests/shellfe/bad_input_parallel.table"})
    for (const auto &b : table_bodies(kSrc + "/" + t)) seeds.push_back(b);
  auto s = fuzz::run("shellfe_input", seeds, 1500, [](const std::string &text) {
    return judged<shellfe::Error>([&] {
      const shellfe::Problem p = shellfe::parse_input(text, "fuzz.in");
      for (const auto &x : p.mesh.nodes)
        if (!x.allFinite()) return fuzz::inconsistent("a node coordinate is not finite");
      for (const auto &kv : p.mesh.node_sets)
        for (int n : kv.second)
          if (n < 0 || n >= (int)p.mesh.nodes.size()) return fuzz::inconsistent("node set " + kv.first + " out of range");
      for (const auto &kv : p.mesh.element_sets)
        for (int e : kv.second)
          if (e < 0 || e >= (int)p.mesh.quads.size()) return fuzz::inconsistent("element set " + kv.first + " out of range");
      return fuzz::accepted();
    });
  });
  expect_no_failures(s);
}

TEST(FuzzReaders, ShellfeQuadMesh) {
  std::ostringstream m;
  m << "# 3 x 2 quads\nnodes 12\n";
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 4; ++i) m << 1 + j * 4 + i << " " << 0.1 * i << " " << 0.1 * j << " 0\n";
  m << "quads 6\n";
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 3; ++i) {
      const int a = 1 + j * 4 + i;
      m << 100 + j * 3 + i << " " << a << " " << a + 1 << " " << a + 5 << " " << a + 4 << "\n";
    }
  m << "nodeset bottom 4\n1 2 3 4\nnodeset top 4\n9 10\n11 12\nelemset all 6\n100 101 102 103 104 105\n";
  const std::string path = "fuzz_quad.mesh";
  auto s = fuzz::run("shellfe_quad_mesh", {m.str()}, 800, [&](const std::string &text) {
    write(path, text);
    return judged<shellfe::Error>([&] {
      shellfe::Mesh mesh;
      shellfe::read_quad_mesh(mesh, path);
      for (const auto &q : mesh.quads)
        for (int n : q)
          if (n < 0 || n >= (int)mesh.nodes.size()) return fuzz::inconsistent("a quad node out of range");
      return fuzz::accepted();
    });
  });
  expect_no_failures(s);
}

TEST(FuzzReaders, ClosureSetup) {
  std::vector<std::string> seeds;
  for (const auto &f : files("closure/setups", ".cfg")) seeds.push_back(fuzz::read_file(f));
  seeds.push_back(fuzz::read_file(kSrc + "/tests/closure/fake_triaxial.cfg"));
  // in the folder of the seeds, so that their relative paths resolve as they do for the real files
  const std::string path = kSrc + "/tests/closure/.fuzz_setup_" + std::to_string(getpid()) + ".cfg";
  auto s = fuzz::run("closure_setup", seeds, 800, [&](const std::string &text) {
    write(path, text);
    return judged<closure::ClosureError>([&] {
      const closure::Setup st = closure::load_setup(path, {});
      for (const auto &ch : st.channels)
        if (!(ch.sigma < 0 ? !ch.sigma_label.empty() : std::isfinite(ch.sigma)))
          return fuzz::inconsistent("channel " + ch.name + ": sigma " + std::to_string(ch.sigma));
      for (const auto &ef : st.effects)
        if (!std::isfinite(ef.probe) || ef.probe == 0) return fuzz::inconsistent("effect " + ef.name + ": probe");
      for (const auto &fe : st.features)
        if (!std::isfinite(fe.x)) return fuzz::inconsistent("feature " + fe.name + ": x");
      if (!(st.search.shrinkage >= 0 && st.search.shrinkage <= 1) || st.search.seeds.size() < 2 ||
          !std::isfinite(st.search.noise_z) || !std::isfinite(st.abscissa_sigma))
        return fuzz::inconsistent("[search] or abscissa_sigma out of range");
      return fuzz::accepted();
    });
  });
  fs::remove(path);
  expect_no_failures(s);
}

TEST(FuzzReaders, ClosureData) {
  struct Pair {
    std::string setup, data;
  };
  const std::vector<Pair> pairs = {{"tests/closure/fake_triaxial.cfg", "data/toyoura_triaxial_49kPa_dense.csv"},
                                   {"closure/setups/hload.cfg", "closure/data/hload_paper_reported.csv"}};
  for (const auto &pr : pairs) {
    const closure::Setup setup = closure::load_setup(kSrc + "/" + pr.setup, {});
    const std::string name = "closure_data_" + fs::path(pr.data).stem().string().substr(0, 8);
    const std::string path = "fuzz_data.csv";
    auto s = fuzz::run(name, {fuzz::read_file(kSrc + "/" + pr.data)}, 1200, [&](const std::string &text) {
      write(path, text);
      return judged<closure::ClosureError>([&] {
        const closure::MeasuredData d = closure::load_measured(setup, path);
        for (const auto &r : d.table.rows)
          if (r.size() != d.table.columns.size()) return fuzz::inconsistent("a row with the wrong number of cells");
        for (const auto &ch : d.channels) {
          if (!(ch.sigma >= 0) || !std::isfinite(ch.sigma)) return fuzz::inconsistent("channel " + ch.name + " sigma " + std::to_string(ch.sigma));
          for (std::size_t k = 0; k < ch.x.size(); ++k)
            if (!std::isfinite(ch.x[k]) || !std::isfinite(ch.y[k])) return fuzz::inconsistent("a non-finite point");
        }
        closure::sim_curve(d.table, d.table.columns.front(), d.table.columns.back());
        return fuzz::accepted();
      });
    });
    expect_no_failures(s);
  }
}

TEST(FuzzReaders, VariableTable) {
  std::vector<std::string> seeds;
  for (const auto &f : files("inputs/checks", ".vars")) seeds.push_back(fuzz::read_file(f));
  auto s = fuzz::run("variable_table", seeds, 1000, [](const std::string &text) {
    try {
      const auto t = dspile::vartable::parse_table(text, "fuzz.vars");
      // every row against a few odd values
      fuzz::Rng r(fuzz::hash(text));
      const auto lookup = [](const std::string &) -> std::optional<std::string> { return std::nullopt; };
      for (const auto &row : t.rows) {
        for (int k = 0; k < 3; ++k) {
          std::string allowed;
          const std::string v = k == 0 ? fuzz::long_token(r) : fuzz::special_values()[r.below(fuzz::special_values().size())];
          dspile::vartable::check_value(row, v, lookup, allowed);
          if (allowed.empty()) return fuzz::inconsistent("row " + row.name + ": no description of what is allowed");
        }
      }
      return fuzz::accepted();
    } catch (const std::runtime_error &e) {
      if (!exactly<std::runtime_error>(e)) throw;
      return fuzz::rejected(e.what());
    }
  });
  expect_no_failures(s);
}

namespace {

// Message-level mutations: a field of a message replaced by an odd value, resized, or its text mutated.
const std::vector<std::int64_t> kOddInts = {0, 1, -1, 2, 3, 4, 7, 1000, std::numeric_limits<std::int32_t>::max(),
                                            std::int64_t(1) << 31, std::int64_t(1) << 32, std::int64_t(1) << 60,
                                            std::int64_t(1) << 61, std::numeric_limits<std::int64_t>::max(),
                                            std::numeric_limits<std::int64_t>::min(), 5 * (std::int64_t(1) << 60)};
const std::vector<double> kOddReals = {0.0, -0.0, 1.0, -1.0, 1e308, -1e308, 4.9e-324,
                                       std::numeric_limits<double>::quiet_NaN(),
                                       std::numeric_limits<double>::infinity(),
                                       -std::numeric_limits<double>::infinity()};

void mutate_message(cpl::Message &m, fuzz::Rng &r) {
  switch (r.below(10)) {
    case 9:
      // counts whose size arithmetic wraps around 2^64 to the sizes actually sent (7 integers, no reals):
      // 7 + nn + 5 ne + np = 7 + 2^64 and 3 nn + np = 2^64 for nn = 5 * 2^60, ne = 2^61, np = 2^60
      if (m.type == cpl::MessageType::Mesh && r.chance(50)) {
        m.ints.resize(7);
        m.ints[2] = 5 * (std::int64_t(1) << 60);
        m.ints[3] = std::int64_t(1) << 61;
        m.ints[4] = std::int64_t(1) << 60;
        m.ints[5] = 0;
        m.reals.clear();
      }
      break;
    case 0: m.type = static_cast<cpl::MessageType>(static_cast<std::int64_t>(r.below(16)) - 1); break;
    case 1: m.step = kOddInts[r.below(kOddInts.size())]; break;
    case 2: m.value = kOddReals[r.below(kOddReals.size())]; break;
    case 3:
      if (!m.ints.empty()) m.ints[r.below(m.ints.size())] = kOddInts[r.below(kOddInts.size())];
      break;
    case 4:
      if (!m.ints.empty()) m.ints[r.below(m.ints.size())] += r.chance(50) ? 1 : -1;
      break;
    case 5: m.ints.resize(r.below(m.ints.size() + 3)); break;
    case 6:
      if (!m.reals.empty()) m.reals[r.below(m.reals.size())] = kOddReals[r.below(kOddReals.size())];
      break;
    case 7: m.reals.resize(r.below(m.reals.size() + 4)); break;
    case 8: m.text = fuzz::mutate(m.text, r, {"plate", "all", "mock 1"}); break;
  }
}

const auto plate = fuzz::grid_plate;

}  // namespace

TEST(FuzzReaders, CouplingMeshMessage) {
  const std::vector<cpl::Message> seeds = fuzz::seed_mesh_messages();
  // The text fuzzer's plumbing (case numbers, crash report, timing) with the message mutated in place: the text
  // argument only picks the case's generator.
  auto s = fuzz::run("coupling_mesh", {"x"}, 1000, [&](const std::string &text) {
    fuzz::Rng r(fuzz::hash(text));
    cpl::Message m = seeds[r.below(seeds.size())];
    for (std::size_t k = 0, n = 1 + r.below(3); k < n; ++k) mutate_message(m, r);
    try {
      const cpl::ShellMesh mesh = cpl::decode_mesh(m);
      mesh.validate();
      try {
        cpl::build_contact_faces(mesh);  // what the DEM side does next with it
      } catch (const std::runtime_error &e) {
        if (!exactly<std::runtime_error>(e)) throw;
      }
      return fuzz::accepted();
    } catch (const cpl::CouplingError &e) {
      return fuzz::rejected(e.what());
    }
  });
  expect_no_failures(s);
}

TEST(FuzzReaders, CouplingServerSession) {
  // A valid session against the mock structure, with a saved state to restore.
  auto session = [](const cpl::Message *restore) {
    std::vector<cpl::Message> ms;
    cpl::Message hello;
    hello.type = cpl::MessageType::Hello;
    hello.ints = {cpl::kProtocolVersion, cpl::kUnitsSI, 10};
    hello.value = 1e-6;
    ms.push_back(hello);
    const cpl::ShellMesh mesh = dspile_test::make_grid_mesh({plate("plate", 0, 1)});
    std::uint64_t sum = mesh.checksum();
    std::int64_t bits;
    std::memcpy(&bits, &sum, sizeof bits);
    cpl::Message ack;
    ack.type = cpl::MessageType::MeshAck;
    ack.ints = {(std::int64_t)mesh.num_nodes(), (std::int64_t)mesh.num_elements(), bits};
    ms.push_back(ack);
    if (restore) ms.push_back(*restore);
    for (int step = 10; step <= 30; step += 10) {
      cpl::Message f;
      f.type = cpl::MessageType::Forces;
      f.step = step;
      f.value = 1e-5;
      f.ints = {step == 20 ? 1 : 0};
      f.reals.assign((step == 20 ? 6 : 3) * mesh.num_nodes(), 0.5);
      ms.push_back(f);
      if (step == 20) {
        cpl::Message save;
        save.type = cpl::MessageType::SaveState;
        save.step = step;
        ms.push_back(save);
      }
    }
    cpl::Message bye;
    bye.type = cpl::MessageType::Shutdown;
    bye.step = 30;
    ms.push_back(bye);
    return ms;
  };
  // the state blob of an unmutated session
  cpl::Message blob;
  {
    dspile_test::MockPartner partner({plate("plate", 0, 1)}, dspile_test::MockOptions{});
    cpl::StructureServer server(partner);
    for (const auto &m : session(nullptr))
      for (const auto &a : server.handle(m))
        if (a.type == cpl::MessageType::StateBlob) blob = a;
    ASSERT_FALSE(server.failed()) << server.error();
    ASSERT_EQ(blob.type, cpl::MessageType::StateBlob);
    blob.type = cpl::MessageType::RestoreState;
  }
  auto s = fuzz::run("coupling_server", {"x"}, 1000, [&](const std::string &text) {
    fuzz::Rng r(fuzz::hash(text));
    auto ms = session(r.chance(50) ? &blob : nullptr);
    for (std::size_t k = 0, n = 1 + r.below(2); k < n; ++k) mutate_message(ms[r.below(ms.size())], r);
    dspile_test::MockPartner partner({plate("plate", 0, 1)}, dspile_test::MockOptions{});
    cpl::StructureServer server(partner);
    for (const auto &m : ms) {
      for (const auto &a : server.handle(m))  // handle() must not throw: it answers with Abort
        if (a.type == cpl::MessageType::Abort && a.text.empty()) return fuzz::inconsistent("an Abort without a reason");
      if (server.failed()) return fuzz::rejected(server.error());
      if (server.finished()) break;
    }
    return fuzz::accepted();
  });
  expect_no_failures(s);
}

// The failures the fuzzer found, each reduced to its smallest case (the fix is named in the message checked).
namespace {
template <class E, class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const E &e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST(FuzzRegressions, ShellfeInput) {
  const std::string mat = "material E 7e10 nu 0.3 thickness 5e-4\n";
  // was: std::bad_alloc after minutes of allocation (or an int overflow of the node numbering)
  EXPECT_NE(error_of<shellfe::Error>([&] {
              shellfe::parse_input(mat + "plate b origin 0 0 0 size 0.06 0.16 divisions 3 2147483647\n", "f.in");
            }).find("allowed: at most 1000000 per plate"),
            std::string::npos);
  // was: accepted, nodes at inf / nan
  for (const char *bad : {"origin inf 0 0", "axis_u nan 1 0", "size inf 0.16"})
    EXPECT_NE(error_of<shellfe::Error>([&] {
                shellfe::parse_input(mat + "plate p " + bad + " size 0.06 0.16 divisions 2 2\n", "f.in");
              }).find("is not a finite number"),
              std::string::npos)
        << bad;
  // was: the (long) cast of 1e300 (undefined), then (int) of 1e10 (undefined)
  EXPECT_NE(error_of<shellfe::Error>([&] {
              shellfe::parse_input(mat + "plate p size 1 1 divisions 1e10 2\n", "f.in");
            }).find("not an integer (32-bit)"),
            std::string::npos);
}

TEST(FuzzRegressions, ShellfeQuadMesh) {
  // was: the word 'x' skipped silently (the set got the next line's ids)
  write("fuzz_reg.mesh", "nodes 4\n1 0 0 0\n2 1 0 0\n3 1 1 0\n4 0 1 0\nquads 1\n10 1 2 3 4\nnodeset a 3\n1 2 x\n3\n");
  shellfe::Mesh m;
  EXPECT_NE(error_of<shellfe::Error>([&] { shellfe::read_quad_mesh(m, "fuzz_reg.mesh"); }).find("'x' is not an id"),
            std::string::npos);
}

TEST(FuzzRegressions, ClosureData) {
  const closure::Setup setup = closure::load_setup(kSrc + "/tests/closure/fake_triaxial.cfg", {});
  const std::string rows = "eps_a_pct,sr,eps_v_pct\n0,1,0\n1,2,-1\n2,3,-2\n";
  // was: a segfault (std::regex's recursion overflowed the stack on a long [unit])
  write("fuzz_reg.csv", "# columns: axial strain [%]; stress ratio [" + std::string(70000, '-') +
                            "]; volumetric strain [%]\n# stress ratio +-0.05, axial strain +-0.1, volumetric strain +-0.1\n" + rows);
  EXPECT_NE(error_of<closure::ClosureError>([&] { closure::load_measured(setup, "fuzz_reg.csv"); }).find("expects [-]"),
            std::string::npos);
  // was: a segfault on a long uncertainty, "ERROR: unexpected: stod" on 1e999
  for (const std::string &v : {std::string(70000, '9'), std::string("1e999")}) {
    write("fuzz_reg.csv", "# columns: axial strain [%]; stress ratio [-]; volumetric strain [%]\n# stress ratio +-" + v +
                              ", axial strain +-0.1, volumetric strain +-0.1\n" + rows);
    EXPECT_NE(error_of<closure::ClosureError>([&] { closure::load_measured(setup, "fuzz_reg.csv"); })
                  .find("is not a finite number"),
              std::string::npos);
  }
}

TEST(FuzzRegressions, VariableTableLongString) {
  // was: a segfault (std::regex_match recursion) for a value of some ten thousand characters
  const auto t = dspile::vartable::parse_table("shellfe_opts string -.* in.x\n", "t.vars");
  std::string allowed;
  EXPECT_FALSE(dspile::vartable::check_value(t.rows.at(0), "-" + std::string(100000, 'a'), nullptr, allowed));
  EXPECT_EQ(allowed, "a string matching -.* of at most 2000 characters");
  EXPECT_TRUE(dspile::vartable::check_value(t.rows.at(0), "-ksp_type", nullptr, allowed));
  EXPECT_EQ(allowed, "a string matching -.*");
}

TEST(FuzzRegressions, CouplingMeshCountsThatWrap) {
  // was: a read far past the message (counts whose sizes wrap around 2^64 to the sizes sent)
  cpl::Message m = cpl::encode_mesh(dspile_test::make_grid_mesh({plate("a", 0, 1)}));
  m.ints.resize(7);
  m.ints[2] = 5 * (std::int64_t(1) << 60);
  m.ints[3] = std::int64_t(1) << 61;
  m.ints[4] = std::int64_t(1) << 60;
  m.ints[5] = 0;
  m.reals.clear();
  EXPECT_NE(error_of<cpl::CouplingError>([&] { cpl::decode_mesh(m); }).find("do not fit a message"), std::string::npos);
}

// Restart of the structure partner and its refusal of non-finite numbers, through the protocol
// (DemClient <-> in-process StructureServer) with shellfe itself as the partner (ShellfePartner):
//  - save -> restore into a fresh partner -> the next answers are the same as those of the partner that went on,
//    bit for bit: static nonlinear (co-rotational rotations, head motion, interface springs, extrapolated motion)
//    and dynamic nonlinear (velocities, accelerations, start-of-step forces of the generalized-alpha scheme);
//  - a restore after the first exchange, of another mesh, or of another kind of partner is refused;
//  - NaN forces are refused on the DEM side (not sent) and by the partner (Abort quoting the step and the node).
#include <gtest/gtest.h>
#include <petscsys.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>

#include "dem_client.h"
#include "inprocess_transport.h"
#include "mock_partner.h"
#include "sheet_pile_problem.h"
#include "shellfe_partner.h"
#include "structure_server.h"

namespace cpl = dspile::coupling;
using shellfe::ShellfePartner;

namespace {

auto *const petsc_env = ::testing::AddGlobalTestEnvironment(new dspile_test::PetscEnvironment);

// The sheet pile of sheet_pile_problem.h, nonlinear, its head pushed in X at 0.05 m/s by the partner.
shellfe::Problem pile(bool dynamic) {
  shellfe::Problem p = dspile_test::sheet_pile_problem(3, 6);
  p.analysis.nonlinear = true;
  p.analysis.dynamic = dynamic;
  if (dynamic) p.analysis.dt = p.analysis.end_time = 2e-4;  // validated only; the partner steps by the DEM interval
  return p;
}

std::unique_ptr<ShellfePartner> make_partner(bool dynamic) {
  std::unique_ptr<ShellfePartner> p(new ShellfePartner(pile(dynamic), {{"pile", -1}}, {"pile.v0", "pile.v1"},
                                                       {{"pile.v1", shellfe::UX, 0.05}}, MPI_COMM_WORLD));
  p->set_extrapolated_motion(true);
  return p;
}

std::unique_ptr<cpl::DemClient> connect(ShellfePartner &p) {
  std::unique_ptr<cpl::DemClient> c(new cpl::DemClient(std::unique_ptr<cpl::Transport>(new cpl::InProcessTransport(p))));
  cpl::HandshakeRequest req;
  req.interval_steps = 10;
  req.dt = 2e-5;
  req.extrapolated_motion = true;  // the partner's own (make_partner): the DEM side must state the same
  c->handshake(req);
  return c;
}

// Exchanges k = from .. to-1 (step 10 k, interval 2e-4 s) with forces and interface stiffnesses that change with
// k; returns every answer (positions, velocities, reactions).
std::vector<std::vector<double>> drive(cpl::DemClient &c, int from, int to) {
  const std::size_t n3 = 3 * c.mesh().num_nodes();
  std::vector<std::vector<double>> out;
  for (int k = from; k < to; ++k) {
    std::vector<double> f(n3), K(n3);
    for (std::size_t i = 0; i < n3; ++i) {
      f[i] = 0.02 * std::sin(0.7 * i + 0.3 * k);
      K[i] = 50.0 + 10.0 * ((i + k) % 3);
    }
    const cpl::PartnerState s = c.exchange(10 * k, 2e-4, f, K);
    out.push_back(s.positions);
    out.push_back(s.velocities);
    out.push_back(s.reactions);
  }
  return out;
}

void round_trip(bool dynamic) {
  std::unique_ptr<ShellfePartner> a = make_partner(dynamic);
  std::unique_ptr<cpl::DemClient> ca = connect(*a);
  drive(*ca, 1, 8);
  const cpl::PartnerStateBlob saved = ca->save_state(75);
  EXPECT_EQ(saved.kind, "shellfe 1");
  const std::vector<std::vector<double>> went_on = drive(*ca, 8, 15);

  std::unique_ptr<ShellfePartner> b = make_partner(dynamic);
  std::unique_ptr<cpl::DemClient> cb = connect(*b);
  cb->restore_state(75, saved);
  // The restored state saves to the same blob (nothing lost or rounded).
  const cpl::PartnerStateBlob again = cb->save_state(75);
  EXPECT_EQ(again.ints, saved.ints);
  EXPECT_EQ(again.reals, saved.reals);
  const std::vector<std::vector<double>> restored = drive(*cb, 8, 15);
  ASSERT_EQ(restored.size(), went_on.size());
  for (std::size_t k = 0; k < went_on.size(); ++k) EXPECT_EQ(restored[k], went_on[k]) << "answer " << k;
  // The test means something only if the plate moved and (dynamic) has a velocity.
  double vmax = 0;
  for (double v : went_on[went_on.size() - 2]) vmax = std::max(vmax, std::abs(v));
  EXPECT_GT(vmax, 1e-3);
  EXPECT_DOUBLE_EQ(b->time(), a->time());
  ca->shutdown(150);
  cb->shutdown(150);
}

}  // namespace

TEST(PartnerRestart, StaticNonlinearContinuesBitForBit) { round_trip(false); }
TEST(PartnerRestart, DynamicNonlinearContinuesBitForBit) { round_trip(true); }

TEST(PartnerRestart, RefusesARestoreAfterTheFirstExchangeOrOfAnotherPartner) {
  std::unique_ptr<ShellfePartner> a = make_partner(false);
  std::unique_ptr<cpl::DemClient> ca = connect(*a);
  drive(*ca, 1, 3);
  const cpl::PartnerStateBlob saved = ca->save_state(25);
  try {
    ca->restore_state(25, saved);
    FAIL() << "restore after an exchange accepted";
  } catch (const cpl::CouplingError &e) {
    EXPECT_NE(std::string(e.what()).find("after the first exchange"), std::string::npos) << e.what();
  }
  // A mock partner's state into shellfe: the server forwards it, shellfe refuses the kind.
  dspile_test::MockPartner mock({dspile_test::GridPlate{}}, dspile_test::MockOptions{});
  cpl::DemClient cm(std::unique_ptr<cpl::Transport>(new cpl::InProcessTransport(mock)));
  cm.handshake(cpl::HandshakeRequest{});
  const cpl::PartnerStateBlob mock_blob = cm.save_state(0);
  std::unique_ptr<ShellfePartner> b = make_partner(false);
  std::unique_ptr<cpl::DemClient> cb = connect(*b);
  try {
    cb->restore_state(25, mock_blob);
    FAIL() << "a mock state restored into shellfe";
  } catch (const cpl::CouplingError &e) {
    // The mock's mesh differs, so the server's mesh check speaks first.
    EXPECT_NE(std::string(e.what()).find("belongs to another FE mesh"), std::string::npos) << e.what();
  }
  cpl::PartnerStateBlob other_kind = saved;
  other_kind.kind = "mock 1";
  std::unique_ptr<ShellfePartner> c = make_partner(false);
  std::unique_ptr<cpl::DemClient> cc = connect(*c);
  try {
    cc->restore_state(25, other_kind);
    FAIL() << "a state of another kind accepted";
  } catch (const cpl::CouplingError &e) {
    EXPECT_NE(std::string(e.what()).find("not a shellfe partner state"), std::string::npos) << e.what();
  }
}

TEST(PartnerNonFinite, DemSideDoesNotSendNanForcesAndTellsThePartner) {
  std::unique_ptr<ShellfePartner> a = make_partner(false);
  auto *t = new cpl::InProcessTransport(*a);
  cpl::DemClient c{std::unique_ptr<cpl::Transport>(t)};
  cpl::HandshakeRequest req;
  req.interval_steps = 10;
  req.extrapolated_motion = true;
  c.handshake(req);
  std::vector<double> f(3 * c.mesh().num_nodes(), 0.0);
  f[3 * 4 + 1] = std::numeric_limits<double>::quiet_NaN();
  try {
    c.exchange(20, 2e-4, f);
    FAIL() << "NaN force sent";
  } catch (const cpl::CouplingError &e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("non-finite force fy of FE node 5 is nan at step 20"), std::string::npos) << w;
  }
  EXPECT_TRUE(t->server().failed());
  EXPECT_NE(t->server().error().find("DEM side aborted the coupling"), std::string::npos) << t->server().error();
}

TEST(PartnerNonFinite, PartnerRefusesNanAndInfForcesWithAnAbortQuotingTheStep) {
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), -std::numeric_limits<double>::infinity()}) {
    std::unique_ptr<ShellfePartner> a = make_partner(false);
    cpl::StructureServer server(*a);
    cpl::Message hello;
    hello.type = cpl::MessageType::Hello;
    hello.ints = {cpl::kProtocolVersion, cpl::kUnitsSI, 10};
    const cpl::ShellMesh mesh = cpl::decode_mesh(server.handle(hello).at(0));
    cpl::Message ack;
    ack.type = cpl::MessageType::MeshAck;
    const std::uint64_t sum = mesh.checksum();
    std::int64_t bits;
    std::memcpy(&bits, &sum, sizeof bits);
    ack.ints = {static_cast<std::int64_t>(mesh.num_nodes()), static_cast<std::int64_t>(mesh.num_elements()), bits};
    ASSERT_EQ(server.handle(ack).at(0).type, cpl::MessageType::Ready);
    cpl::Message f;
    f.type = cpl::MessageType::Forces;
    f.step = 30;
    f.value = 2e-4;
    f.ints = {0};
    f.reals.assign(3 * mesh.num_nodes(), 0.0);
    f.reals[3 * 2 + 2] = bad;
    const std::vector<cpl::Message> r = server.handle(f);
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r[0].type, cpl::MessageType::Abort);
    EXPECT_NE(r[0].text.find("refused non-finite numbers from the DEM side at step 30: force fz of FE node 3 is"),
              std::string::npos)
        << r[0].text;
    EXPECT_TRUE(server.failed());
  }
}

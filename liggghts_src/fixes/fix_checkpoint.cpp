// fix checkpoint (fix_checkpoint.h, doc/fix_checkpoint.md): restart files during a run, renamed when complete.
#include "fix_checkpoint.h"

#include <mpi.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <numeric>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "modify.h"
#include "pair.h"
#include "update.h"
#include "write_restart.h"

#include "run_stop_request.h"
#include "stop_signal_handler.h"
#include "stop_signals.h"

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {

const char *kSyntax =
    "fix ID group checkpoint N PREFIX [keep K] [first yes|no] [signals yes|no] [poll P] [seconds T] [fresh yes|no]";

bool parse_positive_int(const char *s, int &v) {
  char *end = nullptr;
  errno = 0;
  const long x = std::strtol(s, &end, 10);
  if (end == s || *end != '\0' || errno == ERANGE || x < 1 || x > 2147483647L) return false;
  v = static_cast<int>(x);
  return true;
}

}  // namespace

FixCheckpoint::FixCheckpoint(LAMMPS *lmp, int narg, char **arg)
    : Fix(lmp, narg, arg), keep_(2), first_(false), period_(1), signals_(true), poll_(50), seconds_(0),
      last_time_(MPI_Wtime()) {
  bool fresh = false;
  if (narg < 5)
    error->all(FLERR, (std::string("Illegal fix checkpoint command: N and PREFIX needed (syntax: ") + kSyntax + ")")
                          .c_str());
  if (!parse_positive_int(arg[3], period_))
    error->all(FLERR, (std::string("Illegal fix checkpoint command: N = ") + arg[3] +
                       " (allowed: an integer N >= 1, the steps between two checkpoints)").c_str());
  prefix_ = arg[4];
  if (prefix_.empty()) error->all(FLERR, "Illegal fix checkpoint command: PREFIX is empty");
  const std::filesystem::path dir = std::filesystem::path(prefix_).parent_path();
  if (!dir.empty() && !std::filesystem::is_directory(dir))
    error->all(FLERR, ("Illegal fix checkpoint command: PREFIX = " + prefix_ + " (allowed: a prefix in an existing " +
                       "folder; " + dir.string() + " is not one)").c_str());
  for (int iarg = 5; iarg < narg; iarg += 2) {
    const std::string key = arg[iarg], v = iarg + 1 < narg ? arg[iarg + 1] : "";
    if (key == "first" || key == "signals" || key == "fresh") {
      if (v != "yes" && v != "no")
        error->all(FLERR, ("Illegal fix checkpoint command: " + key + " = " + v + " (allowed: yes or no)").c_str());
      (key == "first" ? first_ : key == "signals" ? signals_ : fresh) = v == "yes";
    } else if (key == "keep") {
      if (!parse_positive_int(v.c_str(), keep_))
        error->all(FLERR, ("Illegal fix checkpoint command: keep = " + v +
                           " (allowed: an integer K >= 1, the checkpoints kept)").c_str());
    } else if (key == "poll") {
      if (!parse_positive_int(v.c_str(), poll_))
        error->all(FLERR, ("Illegal fix checkpoint command: poll = " + v +
                           " (allowed: an integer P >= 1, the steps between two checks for a stop signal)").c_str());
    } else if (key == "seconds") {
      char *end = nullptr;
      const double t = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !(t >= 0) || !std::isfinite(t))
        error->all(FLERR, ("Illegal fix checkpoint command: seconds = " + v +
                           " (allowed: a number T >= 0, the wall-clock seconds between two checkpoints; 0: by "
                           "steps only)").c_str());
      seconds_ = t;
    } else {
      error->all(FLERR, ("Illegal fix checkpoint command: keyword '" + key +
                         "' (allowed: keep K, first yes|no, signals yes|no, poll P, seconds T, fresh yes|no; syntax: " +
                         kSyntax + ")").c_str());
    }
  }
  // end_of_step runs every nevery steps: at every checkpoint step and, with signals or seconds, at every poll step
  nevery = polls() ? std::gcd(period_, poll_) : period_;
  // fresh yes: a new run's series starts here. Checkpoints of an earlier run in the same folder would otherwise be
  // taken for this run's (the newest step wins when resuming, and `keep` keeps the highest steps)
  if (fresh && comm->me == 0) {
    std::error_code ec;
    for (const auto &f : checkpoint_files(true)) std::filesystem::remove(f.second, ec);
  }
  MPI_Barrier(world);
  if (signals_) dspile::StopSignalHandler::hold();
}

FixCheckpoint::~FixCheckpoint() {
  if (signals_) dspile::StopSignalHandler::release();
}

int FixCheckpoint::setmask() { return END_OF_STEP; }

// first yes: the state the run starts from, after its set-up has computed the forces (a run killed before its
// first multiple of N resumes from here instead of starting over)
void FixCheckpoint::setup(int) {
  if (first_) write_checkpoint();
}

void FixCheckpoint::end_of_step() {
  const bigint step = update->ntimestep;
  bool written = step % period_ == 0;
  if (written) write_checkpoint();
  if (!polls() || step % poll_ != 0) return;
  const PollResult r = poll_ranks();
  if (r.time_due && !written) {
    write_checkpoint();
    written = true;
  }
  if (r.signo != 0) stop_for_signal(r.signo, written);
}

// One MPI_Allreduce: the largest signal number any rank has caught, and whether `seconds` have passed on rank 0's
// clock since the last checkpoint (rank 0 decides, so every rank writes at the same step).
FixCheckpoint::PollResult FixCheckpoint::poll_ranks() const {
  int mine[2] = {signals_ ? dspile::StopSignalHandler::caught() : 0,
                 comm->me == 0 && seconds_ > 0 && MPI_Wtime() - last_time_ >= seconds_ ? 1 : 0};
  int any[2] = {0, 0};
  MPI_Allreduce(mine, any, 2, MPI_INT, MPI_MAX, world);
  return {any[0], any[1] != 0};
}

// Every rank has the same signo at the same step (the Allreduce above), so every rank throws here: lmp's main
// catches it outside the LAMMPS object, whose destruction closes the dumps and files and shuts the partner down.
void FixCheckpoint::stop_for_signal(int signo, bool written_now) {
  const std::string file = written_now ? last_written_ : write_checkpoint();
  char msg[1024];
  std::snprintf(msg, sizeof msg,
                "fix checkpoint: run stopped by %s at step %lld, after its checkpoint %s; resume from it "
                "(doc/checkpoints.md)",
                dspile::coupling::stop_signal_name(signo), static_cast<long long>(update->ntimestep), file.c_str());
  if (comm->me == 0) {
    if (screen) std::fprintf(screen, "%s\n", msg);
    if (logfile) std::fprintf(logfile, "%s\n", msg);
  }
  std::fflush(nullptr);
  throw dspile::RunStopRequest(msg, 128 + signo);
}

std::string FixCheckpoint::write_checkpoint() {
  const double t0 = MPI_Wtime();
  const std::string file = prefix_ + "_" + std::to_string(static_cast<long long>(update->ntimestep)) + ".restart";
  std::string tmp = file + ".tmp";
  // The pair contact histories live in the neighbour list between two reneighbourings; LIGGGHTS copies them into
  // the per-atom arrays that a restart file stores only at a reneighbouring (fix contacthistory's pre_exchange).
  // Its `restart N` output forces a reneighbouring at the steps it writes, and the write_restart command calls
  // setup_pre_exchange, which copies them if the pair computed since (the pair's computeflag, which the copy
  // clears). A checkpoint at any other step would store the histories of the last reneighbouring. The copy is
  // made here, and the flag put back afterwards: cleared, it would make the next run's set-up skip its own copy,
  // which changed the run after a checkpoint at a run's last step (measured).
  int dim = 0;
  int *computeflag = force->pair ? static_cast<int *>(force->pair->extract("computeflag", dim)) : nullptr;
  const int computed = computeflag ? *computeflag : 0;
  for (int i = 0; i < modify->nfix; ++i)
    if (std::strcmp(modify->fix[i]->style, "contacthistory") == 0) modify->fix[i]->setup_pre_exchange();
  // In a periodic box a grain that crossed a face since the last reneighbouring lies outside the box until the
  // next one wraps it; read_restart cannot place such a grain ("Did not assign all atoms correctly"). The file
  // gets the wrapped positions and image flags (Domain::remap, as the write_restart command applies pbc first);
  // the running system gets its own back, so that its neighbour lists stay valid.
  std::vector<double> x_kept;
  std::vector<tagint> image_kept;
  const int nlocal = atom->nlocal;
  if ((domain->xperiodic || domain->yperiodic || domain->zperiodic) && nlocal > 0) {
    x_kept.assign(&atom->x[0][0], &atom->x[0][0] + 3 * nlocal);
    image_kept.assign(atom->image, atom->image + nlocal);
    for (int i = 0; i < nlocal; ++i) domain->remap(atom->x[i], atom->image[i]);
  }
  // LIGGGHTS' writer, as its `restart N` output uses it during a run (every rank takes part; rank 0 writes)
  WriteRestart(lmp).write(&tmp[0]);
  if (computeflag) *computeflag = computed;
  if (!x_kept.empty()) {
    std::copy(x_kept.begin(), x_kept.end(), &atom->x[0][0]);
    std::copy(image_kept.begin(), image_kept.end(), atom->image);
  }
  int ok = 1;
  std::string why;
  if (comm->me == 0) {
    std::error_code ec;
    std::filesystem::rename(tmp, file, ec);
    if (ec) ok = 0, why = ec.message();
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, world);
  if (!ok) error->all(FLERR, ("fix checkpoint: cannot rename " + tmp + " to " + file + ": " + why).c_str());
  if (comm->me == 0) {
    drop_old_checkpoints();
    char msg[512];
    std::snprintf(msg, sizeof msg, "checkpoint: step %lld written to %s (%.2f s)\n",
                  static_cast<long long>(update->ntimestep), file.c_str(), MPI_Wtime() - t0);
    if (screen) std::fputs(msg, screen), std::fflush(screen);
    if (logfile) std::fputs(msg, logfile), std::fflush(logfile);
  }
  last_written_ = file;
  last_time_ = MPI_Wtime();
  return file;
}

std::vector<std::pair<long long, std::string>> FixCheckpoint::checkpoint_files(bool with_partial) const {
  const std::filesystem::path p(prefix_);
  const std::filesystem::path dir = p.parent_path().empty() ? std::filesystem::path(".") : p.parent_path();
  const std::string head = p.filename().string() + "_";
  std::vector<std::string> tails{".restart"};
  if (with_partial) tails.emplace_back(".restart.tmp");
  std::vector<std::pair<long long, std::string>> found;
  std::error_code ec;
  for (const auto &entry : std::filesystem::directory_iterator(dir, ec)) {
    // PREFIX_<digits> and one of the tails, not another prefix
    const std::string f = entry.path().filename().string();
    for (const std::string &tail : tails) {
      if (f.size() <= head.size() + tail.size() || f.compare(0, head.size(), head) != 0 ||
          f.compare(f.size() - tail.size(), tail.size(), tail) != 0)
        continue;
      const std::string step = f.substr(head.size(), f.size() - head.size() - tail.size());
      if (step.size() < 19 && step.find_first_not_of("0123456789") == std::string::npos)
        found.emplace_back(std::stoll(step), entry.path().string());
    }
  }
  std::sort(found.begin(), found.end());
  return found;
}

void FixCheckpoint::drop_old_checkpoints() const {
  const auto found = checkpoint_files(false);
  std::error_code ec;
  for (size_t i = 0; i + static_cast<size_t>(keep_) < found.size(); ++i) std::filesystem::remove(found[i].second, ec);
}

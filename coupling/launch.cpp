#include "launch.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "mpi_transport.h"

namespace dspile {
namespace coupling {

namespace {

constexpr int kIntercommTag = 4711;
MPI_Comm g_dem_inter = MPI_COMM_NULL;
MPI_Comm g_dem_local = MPI_COMM_WORLD;
bool g_mpmd_ended = false;  // the MPMD session was shut down or aborted by fix shell/couple

struct MpmdSplit {
  MPI_Comm local = MPI_COMM_WORLD;
  MPI_Comm inter = MPI_COMM_NULL;
};

// Splits MPI_COMM_WORLD by MPI_APPNUM; returns {WORLD, NULL} when there is one application.
MpmdSplit split_by_appnum(const char *who) {
  MpmdSplit out;
  int *appnum_attr = nullptr, flag = 0;
  MPI_Comm_get_attr(MPI_COMM_WORLD, MPI_APPNUM, &appnum_attr, &flag);
  const int appnum = flag ? *appnum_attr : 0;
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  int max_app = 0;
  MPI_Allreduce(&appnum, &max_app, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (max_app == 0) return out;
  if (max_app > 1) {
    if (rank == 0)
      std::fprintf(stderr, "ERROR: %s: MPMD launch with %d applications; dspile couples exactly two (lmp : shellfe)\n",
                   who, max_app + 1);
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Comm_split(MPI_COMM_WORLD, appnum, rank, &out.local);
  // Remote leader: the lowest world rank of the other application.
  int candidate = size, other = size;
  if (appnum != 0) candidate = rank;  // ranks of app 1 offer themselves to app 0, and vice versa below
  int lowest_app1 = size, lowest_app0 = size;
  MPI_Allreduce(&candidate, &lowest_app1, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  candidate = appnum == 0 ? rank : size;
  MPI_Allreduce(&candidate, &lowest_app0, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  other = appnum == 0 ? lowest_app1 : lowest_app0;
  MPI_Intercomm_create(out.local, 0, MPI_COMM_WORLD, other, kIntercommTag, &out.inter);
  return out;
}

}  // namespace

MPI_Comm dem_communicator() {
  const MpmdSplit s = split_by_appnum("lmp");
  g_dem_inter = s.inter;
  g_dem_local = s.local;
  return s.local;
}

MPI_Comm mpmd_intercomm() { return g_dem_inter; }

void mpmd_session_ended() { g_mpmd_ended = true; }

void release_mpmd_partner() {
  if (g_dem_inter == MPI_COMM_NULL || g_mpmd_ended) return;
  g_mpmd_ended = true;
  try {
    IntercommTransport link(g_dem_inter, g_dem_local, 10.0, "structure partner");
    link.send(make_abort("the DEM run (lmp) ended without shutting the coupling down: its input has no fix "
                         "shell/couple partner mpmd, stopped before it, or stopped with an ERROR (see lmp's output)"));
  } catch (const CouplingError &) {
    // the partner is gone already: nothing to tell
  }
}

namespace {
// True if `command` names an executable file, directly (with a '/') or through PATH, as MPI_Comm_spawn would
// find it. Checked before spawning because Open MPI ends the whole job when it cannot launch the command.
bool is_executable(const std::string &command) {
  if (command.find('/') != std::string::npos) return access(command.c_str(), X_OK) == 0;
  const char *path = std::getenv("PATH");
  std::string dirs = path ? path : "";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = dirs.find(':', start);
    const std::string dir = dirs.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (access(((dir.empty() ? std::string(".") : dir) + "/" + command).c_str(), X_OK) == 0) return true;
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return false;
}
}  // namespace

MPI_Comm spawn_structure(MPI_Comm dem, const std::string &command, const std::vector<std::string> &args, int nprocs,
                         std::string *error) {
  int me = 0, found = 0;
  MPI_Comm_rank(dem, &me);
  if (me == 0) found = is_executable(command);
  MPI_Bcast(&found, 1, MPI_INT, 0, dem);
  if (!found) {
    if (error) *error = "MPI_Comm_spawn: cannot execute '" + command + "' (no such executable file, directly or in PATH)";
    return MPI_COMM_NULL;
  }
  std::vector<char *> argv;
  for (const std::string &a : args) argv.push_back(const_cast<char *>(a.c_str()));
  argv.push_back(nullptr);
  std::vector<int> codes(nprocs, MPI_SUCCESS);
  MPI_Comm inter = MPI_COMM_NULL;
  // Errors come back as codes so that the fix can report them with the command it tried.
  MPI_Comm_set_errhandler(dem, MPI_ERRORS_RETURN);
  // The spawned ranks come on top of the DEM ranks: allow more processes than slots (cores) for them, otherwise
  // Open MPI 4 refuses to place them and MPI_Comm_spawn never returns. (Open MPI's "map_by" info key; other MPI
  // implementations ignore keys they do not know.)
  MPI_Info info;
  MPI_Info_create(&info);
  MPI_Info_set(info, "map_by", "slot:OVERSUBSCRIBE");
  const int rc = MPI_Comm_spawn(command.c_str(), argv.data(), nprocs, info, 0, dem, &inter, codes.data());
  MPI_Info_free(&info);
  MPI_Comm_set_errhandler(dem, MPI_ERRORS_ARE_FATAL);
  int failed = rc != MPI_SUCCESS;
  for (int c : codes) failed |= c != MPI_SUCCESS;
  if (failed) {
    char msg[MPI_MAX_ERROR_STRING] = "";
    int len = 0;
    MPI_Error_string(rc != MPI_SUCCESS ? rc : codes[0], msg, &len);
    if (error) *error = "MPI_Comm_spawn of '" + command + "' with " + std::to_string(nprocs) + " processes failed: " + msg;
    return MPI_COMM_NULL;
  }
  return inter;
}

StructureConnection structure_connect() {
  StructureConnection c;
  MPI_Comm parent = MPI_COMM_NULL;
  MPI_Comm_get_parent(&parent);
  if (parent != MPI_COMM_NULL) {
    c.local = MPI_COMM_WORLD;  // a spawned group has its own MPI_COMM_WORLD
    c.inter = parent;
    c.spawned = true;
    return c;
  }
  const MpmdSplit s = split_by_appnum("structure");
  c.local = s.local;
  c.inter = s.inter;
  return c;
}

}  // namespace coupling
}  // namespace dspile

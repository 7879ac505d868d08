// fix shell/couple's messages to the user: one line to LIGGGHTS' screen and log file (rank 0 calls it).
#ifndef DSPILE_SHELL_COUPLE_LOG_H
#define DSPILE_SHELL_COUPLE_LOG_H

#include <cstdio>

namespace LAMMPS_NS {

inline void shell_couple_log(FILE *screen, FILE *logfile, const char *line) {
  if (screen) fputs(line, screen);
  if (logfile) fputs(line, logfile);
}

}  // namespace LAMMPS_NS

#endif

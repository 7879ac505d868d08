// Registers every dspile style into libliggghts' run-time tables. Called by lmp once the LAMMPS object exists.
#ifndef DSPILE_REGISTER_STYLES_H
#define DSPILE_REGISTER_STYLES_H

namespace LAMMPS_NS { class LAMMPS; }

namespace dspile {

// Contact models (ContactModels::Factory names, PairStyles/Walls factories): process-wide, idempotent.
void register_contact_styles();

// Fixes and computes (Modify::fix_map, Modify::compute_map of this LAMMPS instance).
void register_fix_and_compute_styles(LAMMPS_NS::LAMMPS *lmp);

// The shell coupling fix (fix shell/couple), in its own table so the coupling code stays in one place.
void register_coupling_styles(LAMMPS_NS::LAMMPS *lmp);

// Input-script commands (Input::command_map of this LAMMPS instance): check_variables.
void register_command_styles(LAMMPS_NS::LAMMPS *lmp);

// Everything above, in the order lmp needs it (contact styles are process-wide and come first).
inline void register_all_styles(LAMMPS_NS::LAMMPS *lmp) {
  register_fix_and_compute_styles(lmp);
  register_coupling_styles(lmp);
  register_command_styles(lmp);
}

}  // namespace dspile

#endif

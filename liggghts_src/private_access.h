// Reading a private data member of a libliggghts class without rebuilding LIGGGHTS.
//
// Superseded by liggghts_internals.h, which names every non-public member dspile reads (the Variable members of
// commands/check_variables.cpp and Modify::fix_map of tests/fixes/test_fix_support.cpp too); those two files still
// use this header directly and move to liggghts_internals.h with their owners' next change.
//
// LIGGGHTS keeps its fix and compute style tables (Modify::fix_map, Modify::compute_map) private and fills
// them at compile time from style_fix.h / style_compute.h. dspile is a run-time add-on to Debian's
// libliggghts, so lmp must insert its styles into those tables after the LAMMPS object is built.
//
// The C++ rule used here ([temp.explicit]/12 in C++17: access checking does not apply to the names in an
// explicit template instantiation) lets an explicit instantiation name a private member pointer; a friend
// function defined in that instantiation hands the pointer out. This is standard C++, not "#define private".
#ifndef DSPILE_PRIVATE_ACCESS_H
#define DSPILE_PRIVATE_ACCESS_H

namespace dspile {

template <typename Tag, typename Tag::type Member>
struct PrivateMemberRob {
  friend typename Tag::type get(Tag) { return Member; }
};

}  // namespace dspile

// DSPILE_PRIVATE_MEMBER(tag, Class, MemberType, member), used inside namespace dspile: after it,
// (obj.*get(tag{})) is obj.member.
#define DSPILE_PRIVATE_MEMBER(TAG, CLASS, MEMBER_TYPE, MEMBER)            \
  struct TAG {                                                            \
    typedef MEMBER_TYPE CLASS::*type;                                     \
    friend type get(TAG);                                                 \
  };                                                                      \
  template struct ::dspile::PrivateMemberRob<TAG, &CLASS::MEMBER>;

#endif

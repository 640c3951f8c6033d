// gnclab's version (the project's, CMakeLists.txt) and the git revision it was built from
// ("unknown" outside a git checkout; "-dirty" when the tree had uncommitted changes).
#pragma once

namespace gnc {
extern const char* const version;
extern const char* const git_revision;
}  // namespace gnc

#pragma once
/// What build this is.

namespace peribeam {

/// Version of peribeam ("0.1.0").
const char* version();
/// Git commit the binary was built from, with "-dirty" when tracked files had changes; "" when the
/// source was not a git checkout.
const char* git_commit();

}  // namespace peribeam

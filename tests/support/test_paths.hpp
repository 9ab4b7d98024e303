// Where the tests find their inputs and the built programs: the source tree (golden data, the
// shipped DBC files, the example config) and the build tree (bin/, scratch files). Defined in one
// translation unit so that the checkout's absolute path is on the command line of that unit only:
// every other test object then hashes the same from any clone, and ccache reuses it
// (docs/testing.md "CI").
#pragma once

#include <string>

namespace cgw::test {

const std::string& source_dir();  // the checkout, absolute
const std::string& binary_dir();  // the build tree, absolute
// The program that runs the tree's executables on this host: empty on a native build, the
// cross build's CMAKE_CROSSCOMPILING_EMULATOR (qemu-aarch64-static) otherwise. A test that
// starts one of the tree's programs puts it in front.
const std::string& program_emulator();

}  // namespace cgw::test

# Cross build for arm64 (aarch64) gateways with Debian's crossbuild-essential-arm64 and the
# multiarch :arm64 -dev packages (tools/install-deps --arm64 installs both):
#
#   cmake -S . -B build-arm64 -G Ninja -DCMAKE_TOOLCHAIN_FILE=cmake/toolchain-aarch64-linux-gnu.cmake
#
# Libraries and CMake package files are taken from the arm64 multiarch directories
# (/usr/lib/aarch64-linux-gnu, /usr/include/aarch64-linux-gnu); arch-independent ones (Eigen,
# CLI11, nlohmann-json, the headers of Boost) from /usr as usual. Test executables run under
# qemu-user (CMAKE_CROSSCOMPILING_EMULATOR), explicitly, so that CI needs no binfmt_misc.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(CGW_DEB_ARCH arm64)

set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)

# Search programs on the build machine, libraries and headers in the arm64 multiarch paths
# (which sit in the build machine's /usr: no separate sysroot with Debian's multiarch).
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)

# The guest runs on the multiarch arm64 runtime (libc6:arm64, libstdc++6:arm64 and the libraries
# of the :arm64 -dev packages, as on a Debian arm64 machine): the interpreter the binaries name,
# /lib/ld-linux-aarch64.so.1, is on the build machine, so qemu needs no -L. Not
# `-L /usr/aarch64-linux-gnu`: that took ld.so from the cross toolchain's libc6-arm64-cross
# (2.36-8cross1) while ld.so still found libc.so.6 of libc6:arm64 (2.36-9+deb12u15) in
# /lib/aarch64-linux-gnu, and the two disagree on glibc's private layout: the first
# pthread_create looped for ever in the thread-stack cache, so every test that starts a thread
# (the pty reader tests) hung.
find_program(CGW_QEMU_AARCH64 qemu-aarch64-static)
if(CGW_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${CGW_QEMU_AARCH64})
endif()

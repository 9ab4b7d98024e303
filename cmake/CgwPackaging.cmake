# The Debian package (CPack DEB): `cmake --build <build> --target package`, or tools/package,
# which also runs lintian and the install check. What goes in is whatever `cmake --install`
# installs with prefix /usr; the maintainer scripts and the conffile list are in
# packaging/debian/. docs/deployment.md lists the contents and explains the lintian tags left.
#
# The binaries are stripped into a second package, compass-gateway-dbgsym (.ddeb), which needs
# a build type with debug info: RelWithDebInfo (-O2 -g, Debian's usual flags) is what
# tools/package configures. Dependencies come from dpkg-shlibdeps, which also works for a cross
# build (cmake/toolchain-aarch64-linux-gnu.cmake) since it reads the :arm64 packages' shlibs.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME compass-gateway)
set(CPACK_PACKAGE_VENDOR "compass-gateway")
set(CPACK_PACKAGE_CONTACT "compass-gateway maintainers <maintainers@users.noreply.compassgateway.example>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "electronic compass to CAN bus gateway with misalignment calibration")
# The extended description (CPack puts the summary first and indents these lines itself; an
# empty line becomes the " ." paragraph break).
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "compass-gateway reads an electronic compass over a serial line (Honeywell
HMR3300/HMR3000, OceanServer OS5000, NMEA 0183), removes the compass's
installation (misalignment) error and puts compensated heading, attitude and
magnetic field on a CAN bus (SocketCAN): its own protocol, NMEA 2000 or J1939.
A rotation calibration runs on command over CAN and is kept across restarts.

The package holds the daemon and its systemd unit, compass-calibrate (offline
calibration from a logged swing), compass-decode (candump decoder) and
compass-sim (a simulated compass on a pty), and the DBC files of the three
networks under /usr/share/compass-gateway.")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # compass-gateway_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# adduser: the postinst makes the system user; the rest comes from dpkg-shlibdeps.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "adduser")
set(CPACK_DEBIAN_DEBUGINFO_PACKAGE ON)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${PROJECT_SOURCE_DIR}/packaging/debian/postinst
    ${PROJECT_SOURCE_DIR}/packaging/debian/prerm
    ${PROJECT_SOURCE_DIR}/packaging/debian/postrm
    ${PROJECT_SOURCE_DIR}/packaging/debian/conffiles)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION TRUE)
# Install with DESTDIR and prefix /usr, so that the deployment rules put the configuration in
# /etc (gateway/install_deployment.cmake) and the state directory in /var/lib.
set(CPACK_SET_DESTDIR ON)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_INSTALL_PREFIX /usr)
if(CMAKE_CROSSCOMPILING AND CGW_DEB_ARCH)
  set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${CGW_DEB_ARCH})
endif()
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})

# /usr/share/doc/compass-gateway: copyright and changelog, as Debian policy wants them.
set(_cgw_doc ${CMAKE_INSTALL_DATADIR}/doc/compass-gateway)
add_custom_command(
  OUTPUT ${PROJECT_BINARY_DIR}/packaging/changelog.gz
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/packaging
  COMMAND ${CMAKE_COMMAND} -E copy ${PROJECT_SOURCE_DIR}/packaging/debian/changelog
          ${PROJECT_BINARY_DIR}/packaging/changelog
  COMMAND gzip -9nf ${PROJECT_BINARY_DIR}/packaging/changelog
  DEPENDS ${PROJECT_SOURCE_DIR}/packaging/debian/changelog
  VERBATIM)
add_custom_target(package-doc ALL DEPENDS ${PROJECT_BINARY_DIR}/packaging/changelog.gz)
install(FILES ${PROJECT_BINARY_DIR}/packaging/changelog.gz
              ${PROJECT_SOURCE_DIR}/packaging/debian/copyright
        DESTINATION ${_cgw_doc})

include(CPack)

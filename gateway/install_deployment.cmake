# Install-time part of gateway/CMakeLists.txt (runs inside `cmake --install`, which sets
# CMAKE_INSTALL_PREFIX and honours DESTDIR): the systemd unit, rewritten for the prefix, to
# lib/systemd/system; the example configuration to share/compass-gateway; and the live
# configuration etc/compass-gateway/compass-gateway.toml, only if it does not exist yet; the
# empty state directory var/lib/compass-gateway.

# Absolute directory of a GNUInstallDirs-style relative dir, with GNUInstallDirs' special cases
# for the system configuration and state directories (/usr -> /etc, /opt/x -> /etc/opt/x).
function(_cgw_full out dir kind)
  if(IS_ABSOLUTE "${dir}")
    set(full "${dir}")
  elseif(kind STREQUAL "system" AND CMAKE_INSTALL_PREFIX STREQUAL "/usr")
    set(full "/${dir}")
  elseif(kind STREQUAL "system" AND CMAKE_INSTALL_PREFIX MATCHES "^/opt/")
    set(full "/${dir}${CMAKE_INSTALL_PREFIX}")
  else()
    set(full "${CMAKE_INSTALL_PREFIX}/${dir}")
  endif()
  set(${out} "${full}" PARENT_SCOPE)
endfunction()

_cgw_full(_bindir "${CGW_BINDIR}" bin)
_cgw_full(_sysconfdir "${CGW_SYSCONFDIR}" system)
_cgw_full(_datadir "${CGW_DATADIR}" data)
_cgw_full(_localstatedir "${CGW_LOCALSTATEDIR}" system)

file(READ "${CGW_UNIT_SOURCE}" _unit)
string(REPLACE "/usr/bin/compass-gateway" "${_bindir}/compass-gateway" _unit "${_unit}")
string(REPLACE "/etc/compass-gateway/" "${_sysconfdir}/compass-gateway/" _unit "${_unit}")
set(_staged "${CGW_STAGING_DIR}/compass-gateway.service")
file(WRITE "${_staged}" "${_unit}")
file(INSTALL "${_staged}" DESTINATION "${CMAKE_INSTALL_PREFIX}/lib/systemd/system")

file(INSTALL "${CGW_EXAMPLE_CONFIG}" DESTINATION "${_datadir}/compass-gateway")

if(EXISTS "$ENV{DESTDIR}${_sysconfdir}/compass-gateway/compass-gateway.toml")
  message(STATUS "Keeping: $ENV{DESTDIR}${_sysconfdir}/compass-gateway/compass-gateway.toml")
else()
  file(INSTALL "${CGW_EXAMPLE_CONFIG}" DESTINATION "${_sysconfdir}/compass-gateway"
       RENAME compass-gateway.toml)
endif()

# The state directory (the calibration file). The unit's StateDirectory= makes it too and gives it
# to the service user; the package ships it so that dpkg knows it (packaging/debian/postinst).
file(MAKE_DIRECTORY "$ENV{DESTDIR}${_localstatedir}/lib/compass-gateway")

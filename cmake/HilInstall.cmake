# Install rules: `cmake --install <build>` puts the programs, the shipped configurations, the
# systemd units and the sysusers/tmpfiles/journald snippets in place. For a lab machine configure
# with -DCMAKE_INSTALL_PREFIX=/usr (configuration then in /etc/hil-rig); the default /usr/local
# puts it in /usr/local/etc/hil-rig. systemd searches <prefix>/lib/... for /usr and /usr/local.
# See docs/deployment.md.
include(GNUInstallDirs)

# The units and example configurations carry the paths of the configured prefix (ExecStart=,
# the config folder), so `cmake --install --prefix OTHER` would install programs under OTHER and
# units pointing at the old prefix. Refused: configure with -DCMAKE_INSTALL_PREFIX=OTHER instead
# (DESTDIR= for a staging root is fine: it keeps the paths).
install(CODE "
  if(NOT CMAKE_INSTALL_PREFIX STREQUAL \"${CMAKE_INSTALL_PREFIX}\")
    message(FATAL_ERROR \"this build was configured for prefix ${CMAKE_INSTALL_PREFIX}; its units \"
      \"and configurations name that prefix, so it cannot be installed to \${CMAKE_INSTALL_PREFIX}. \"
      \"Configure with -DCMAKE_INSTALL_PREFIX=\${CMAKE_INSTALL_PREFIX} (or use DESTDIR= to stage).\")
  endif()")

set(HIL_BINDIR ${CMAKE_INSTALL_FULL_BINDIR})
set(HIL_DATADIR ${CMAKE_INSTALL_FULL_DATADIR}/hil-rig)
set(HIL_DOCDIR ${CMAKE_INSTALL_FULL_DATADIR}/doc/hil-rig)
set(HIL_CONFDIR ${CMAKE_INSTALL_FULL_SYSCONFDIR}/hil-rig)
# Where configuration is installed: /etc/hil-rig for prefix /usr (absolute, as GNUInstallDirs
# does), <prefix>/etc/hil-rig otherwise (relative, so `cmake --install --prefix` stays inside it).
if(IS_ABSOLUTE ${CMAKE_INSTALL_SYSCONFDIR} OR CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(hil_confdir_dest ${HIL_CONFDIR})
else()
  set(hil_confdir_dest ${CMAKE_INSTALL_SYSCONFDIR}/hil-rig)
endif()
set(hil_docdir_dest ${CMAKE_INSTALL_DATADIR}/doc/hil-rig)
# Relative to the prefix on purpose: not CMAKE_INSTALL_LIBDIR (lib/x86_64-linux-gnu on Debian).
set(HIL_SYSTEMD_LIBDIR lib)

foreach(program hil-rig hil-fw hil-monitor hil-soak)
  if(TARGET ${program})
    install(TARGETS ${program} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()

# The Cortex-M images and their qemu launcher (firmware/CMakeLists.txt; docs/firmware.md): hil-mcu
# finds them in <bindir>/../share/hil-rig/mcu/<board>.
install(PROGRAMS ${CMAKE_SOURCE_DIR}/firmware/mcu/hil-mcu DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_BINARY_DIR}/share/hil-rig/mcu/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hil-rig/mcu
  FILES_MATCHING PATTERN "*.elf" PATTERN "*.budget.txt")

# Shipped configurations: plant presets (hil-rig finds <bindir>/../share/hil-rig/plants) and DDS.
install(DIRECTORY ${CMAKE_SOURCE_DIR}/config/plants/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hil-rig/plants
        FILES_MATCHING PATTERN "*.toml")
install(FILES ${CMAKE_SOURCE_DIR}/config/dds-loopback.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/hil-rig)
# The validation scenario library (docs/scenarios.md); its presets are named ../../plants/...
install(DIRECTORY ${CMAKE_SOURCE_DIR}/config/scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hil-rig/scenarios
        FILES_MATCHING PATTERN "*.toml")

# Units and the example configurations carry the install paths.
set(hil_units hil-rig@.service hil-monitor@.service hil-soak@.service)
foreach(unit ${hil_units})
  configure_file(${CMAKE_SOURCE_DIR}/systemd/${unit}.in ${CMAKE_BINARY_DIR}/systemd/${unit} @ONLY)
  install(FILES ${CMAKE_BINARY_DIR}/systemd/${unit} DESTINATION ${HIL_SYSTEMD_LIBDIR}/systemd/system)
endforeach()
install(FILES ${CMAKE_SOURCE_DIR}/systemd/hil-soak@.timer DESTINATION ${HIL_SYSTEMD_LIBDIR}/systemd/system)
install(FILES ${CMAKE_SOURCE_DIR}/systemd/sysusers.d/hil-rig.conf DESTINATION ${HIL_SYSTEMD_LIBDIR}/sysusers.d)
install(FILES ${CMAKE_SOURCE_DIR}/systemd/tmpfiles.d/hil-rig.conf DESTINATION ${HIL_SYSTEMD_LIBDIR}/tmpfiles.d)
install(FILES ${CMAKE_SOURCE_DIR}/systemd/journald/journald@hil.conf
        DESTINATION ${HIL_SYSTEMD_LIBDIR}/systemd/journald@hil.conf.d RENAME 50-hil-rig.conf)

# The rig example twice: with the install paths (installed) and with this build tree's paths
# (build/config/rig-example.toml, usable as it is: hil-rig --config build/config/rig-example.toml).
set(HIL_STATEDIR /var/lib/hil-rig)
configure_file(${CMAKE_SOURCE_DIR}/config/rig-example.toml.in
               ${CMAKE_BINARY_DIR}/install-config/rig-example.toml @ONLY)
block()
  set(HIL_CONFDIR ${CMAKE_BINARY_DIR}/config)
  set(HIL_BINDIR ${CMAKE_BINARY_DIR}/bin)
  set(HIL_DATADIR ${CMAKE_SOURCE_DIR}/config)
  set(HIL_STATEDIR ${CMAKE_BINARY_DIR})
  configure_file(${CMAKE_SOURCE_DIR}/config/rig-example.toml.in
                 ${CMAKE_BINARY_DIR}/config/rig-example.toml @ONLY)
endblock()
install(FILES ${CMAKE_BINARY_DIR}/install-config/rig-example.toml DESTINATION ${hil_confdir_dest}
        RENAME example.toml)
install(FILES ${CMAKE_SOURCE_DIR}/config/soak-example.toml DESTINATION ${hil_confdir_dest}/soak RENAME example.toml)
install(FILES ${CMAKE_BINARY_DIR}/install-config/rig-example.toml ${CMAKE_SOURCE_DIR}/config/soak-example.toml
              ${CMAKE_SOURCE_DIR}/config/soak-ci.toml
              ${CMAKE_SOURCE_DIR}/docs/deployment.md ${CMAKE_SOURCE_DIR}/docs/soak.md
        DESTINATION ${hil_docdir_dest})

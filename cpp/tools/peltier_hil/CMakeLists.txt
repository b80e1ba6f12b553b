# fracpp-peltier-hil: the firmware ELF on simavr's ATmega328P against the simulated plant
# (peltier_hil.cpp). Built when simavr's development files are found (FRACPP_BUILD_HIL).
add_executable(fracpp-peltier-hil peltier_hil.cpp)
target_link_libraries(fracpp-peltier-hil PRIVATE fracpp PkgConfig::SIMAVR fracpp_warnings)
if(SKBUILD)
  # Next to the Python package, where fracpp.lab.hil finds it.
  install(TARGETS fracpp-peltier-hil DESTINATION fracpp/bin)
else()
  install(TARGETS fracpp-peltier-hil DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

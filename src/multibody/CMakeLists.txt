# The independent multibody engine (docs/model.md §9), an optional component: Bullet's double
# precision build from libbullet-dev (scripts/setup.sh installs it). Without it the library
# builds and `simulate --engine multibody` says how to get it. The only library that links Bullet.
option(PIPECLIMB_MULTIBODY "Build the multibody engine (needs libbullet-dev)" ON)
pipeclimb_library(multibody SOURCES multibody.cpp DEPS core network geometry robot kinematics dynamics)
if(PIPECLIMB_MULTIBODY)
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(BULLET IMPORTED_TARGET bullet-float64)
  endif()
  if(BULLET_FOUND)
    target_link_libraries(pc_multibody PRIVATE PkgConfig::BULLET)
    target_compile_definitions(pc_multibody PRIVATE PIPECLIMB_HAVE_BULLET=1)
    message(STATUS "multibody engine: Bullet ${BULLET_VERSION} (double precision)")
  else()
    message(WARNING "libbullet-dev not found: simulate --engine multibody will say so")
  endif()
endif()

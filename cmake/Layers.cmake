# The layers, bottom up (docs/design.md). A layer links only layers below it: pipeclimb_library()
# refuses a link to one at or above its own place, so a back edge fails the configure step, and
# tests/layers_test.py checks the same for every #include.
set(PIPECLIMB_LAYERS core standards network pcf geometry robot kinematics mechanics dynamics
    multibody verdicts records study survey design scene3d render report cli)

# pipeclimb_library(NAME SOURCES file... [DEPS layer...] [PRIVATE_LIBS lib...] [PUBLIC_LIBS lib...])
# defines the static library pc_NAME for layer NAME.
function(pipeclimb_library name)
  cmake_parse_arguments(L "" "" "SOURCES;DEPS;PRIVATE_LIBS;PUBLIC_LIBS" ${ARGN})
  list(FIND PIPECLIMB_LAYERS ${name} rank)
  if(rank EQUAL -1)
    message(FATAL_ERROR "pipeclimb_library: ${name} is not a layer (${PIPECLIMB_LAYERS})")
  endif()
  set(libs)
  foreach(dep IN LISTS L_DEPS)
    list(FIND PIPECLIMB_LAYERS ${dep} dep_rank)
    if(dep_rank EQUAL -1 OR NOT dep_rank LESS rank)
      message(FATAL_ERROR "layer ${name} may not link ${dep}: a layer links only the layers below it "
                          "(${PIPECLIMB_LAYERS})")
    endif()
    list(APPEND libs pc_${dep})
  endforeach()
  add_library(pc_${name} STATIC ${L_SOURCES})
  target_include_directories(pc_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(pc_${name} PUBLIC ${libs} ${L_PUBLIC_LIBS} PRIVATE ${L_PRIVATE_LIBS})
endfunction()

foreach(variant no_entry:0 bad_abi:1 bad_layout:2 newer_minor:3)
  string(REPLACE ":" ";" parts ${variant})
  list(GET parts 0 name)
  list(GET parts 1 code)
  add_library(pegnav_broken_${name} MODULE entries.cpp)
  target_link_libraries(pegnav_broken_${name} PRIVATE pegnav::plugin)
  target_compile_definitions(pegnav_broken_${name} PRIVATE BROKEN_KIND=${code})
  set_target_properties(pegnav_broken_${name} PROPERTIES PREFIX "pegnav_" OUTPUT_NAME ${name}
    LIBRARY_OUTPUT_DIRECTORY ${PEGNAV_TEST_PLUGIN_DIR} CXX_VISIBILITY_PRESET hidden)
endforeach()
# Not an ELF file at all.
file(WRITE ${PEGNAV_TEST_PLUGIN_DIR}/garbage.so "this is not a shared object\n")

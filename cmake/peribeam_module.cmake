# peribeam_module(NAME sources...): a library opened at run time with dlopen (core/lazy_module.hpp)
# instead of linked, so that its heavy dependencies load only when a scene needs them. Modules go
# to <build>/lib/peribeam and <prefix>/lib/peribeam, where modules_search_path() finds them. They
# export one C entry point (default visibility) and nothing else: the copies of core code they link
# statically stay private to them.
set(PERIBEAM_MODULE_DIR ${CMAKE_BINARY_DIR}/lib/peribeam)
function(peribeam_module name)
  add_library(${name} MODULE ${ARGN})
  set_target_properties(${name} PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${PERIBEAM_MODULE_DIR}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(${name} PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined -Wl,--as-needed)
  install(TARGETS ${name} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/peribeam)
endfunction()

# IDL message types, generated at build time (never committed).
#
# alight_add_idl(TARGET ROOT DIR PACKAGES pkg... [INCLUDE_ROOTS dir...] [LINK target...])
#   Runs fastddsgen (-cs -typeros2) on DIR/<pkg>/msg/*.idl, one run a package, into the build
#   tree, and builds the generated types into the static library TARGET (position-independent,
#   linked with fastcdr). Include a type as "<pkg>/msg/<Type>.h"; C++ namespace <pkg>::msg.
#   INCLUDE_ROOTS: folders of other IDL packages these include; LINK: their libraries.
#
# alight_idl_schemas(OUTPUT FILE FUNCTION NAME ROOTS dir... TYPES pkg/msg/Type...)
#   Writes FILE, a C++ source defining `const char* NAME(std::string_view schema_name)`: for
#   "pkg::msg::Type" the IDL of that type and of everything it uses, one self-contained text
#   (dependencies first, #include lines removed), as an MCAP "omgidl" schema needs; nullptr
#   for an unknown name.

#
# Used in the alight tree and, installed with the SDK, by a plugin's own build
# (find_package(alight): docs/writing-a-stage.md).

find_program(ALIGHT_FASTDDSGEN fastddsgen)
set(ALIGHT_IDL_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/idl_schema.cmake)

function(alight_add_idl target)
  cmake_parse_arguments(A "" "ROOT" "PACKAGES;INCLUDE_ROOTS;LINK" ${ARGN})
  if(NOT ALIGHT_FASTDDSGEN)
    message(FATAL_ERROR "alight_add_idl(${target}): fastddsgen not found (Debian: apt-get install fastddsgen)")
  endif()
  if(NOT TARGET fastcdr)
    find_package(fastcdr REQUIRED)
  endif()
  set(gen ${CMAKE_CURRENT_BINARY_DIR}/idl_gen)
  set(sources "")
  set(include_flags -I ${A_ROOT})
  foreach(r ${A_INCLUDE_ROOTS})
    list(APPEND include_flags -I ${r})
  endforeach()
  foreach(pkg ${A_PACKAGES})
    file(GLOB idls CONFIGURE_DEPENDS ${A_ROOT}/${pkg}/msg/*.idl)
    set(outs "")
    foreach(idl ${idls})
      get_filename_component(t ${idl} NAME_WE)
      list(APPEND outs ${gen}/${pkg}/msg/${t}.cxx ${gen}/${pkg}/msg/${t}.h)
      list(APPEND sources ${gen}/${pkg}/msg/${t}.cxx)
    endforeach()
    file(GLOB_RECURSE all_idls CONFIGURE_DEPENDS ${A_ROOT}/*.idl)
    # Each run its own temporary folder (-t): fastddsgen preprocesses every IDL
    # it reads, included ones too, into <temp>/<Type>.idl.cc, by default in
    # /tmp, where two runs at once (packages built in parallel, or two builds)
    # would overwrite each other's files and fail.
    add_custom_command(
      OUTPUT ${outs}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}/${pkg}/msg ${gen}/${pkg}/tmp
      COMMAND ${ALIGHT_FASTDDSGEN} -cs -replace -typeros2 -t ${gen}/${pkg}/tmp ${include_flags} -d ${gen}/${pkg}/msg ${idls} > /dev/null
      DEPENDS ${all_idls}
      COMMENT "fastddsgen: ${pkg}"
      VERBATIM)
  endforeach()
  add_library(${target} STATIC ${sources})
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${target} PUBLIC ${gen})
  # Generated code: not ours to warn about.
  target_compile_options(${target} PRIVATE -w)
  target_link_libraries(${target} PUBLIC fastcdr ${A_LINK})
endfunction()

function(alight_idl_schemas)
  cmake_parse_arguments(A "" "OUTPUT;FUNCTION" "ROOTS;TYPES" ${ARGN})
  set(deps "")
  foreach(r ${A_ROOTS})
    file(GLOB_RECURSE idls CONFIGURE_DEPENDS ${r}/*.idl)
    list(APPEND deps ${idls})
  endforeach()
  string(REPLACE ";" "," roots "${A_ROOTS}")
  string(REPLACE ";" "," types "${A_TYPES}")
  add_custom_command(
    OUTPUT ${A_OUTPUT}
    COMMAND ${CMAKE_COMMAND} -DOUTPUT=${A_OUTPUT} -DFUNCTION=${A_FUNCTION} -DROOTS=${roots} -DTYPES=${types}
            -P ${ALIGHT_IDL_SCRIPT}
    DEPENDS ${deps} ${ALIGHT_IDL_SCRIPT}
    COMMENT "IDL schemas: ${A_FUNCTION}"
    VERBATIM)
endfunction()

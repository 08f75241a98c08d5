# SPDX-License-Identifier: MIT
# Helpers for the firmware: read a Verilog file list, verilate one top into a static library,
# add an RTL-vs-model GoogleTest, lint a top with Verilator, synthesize a top with yosys.
find_program(PETMOCO_VERILATOR_WRAPPER NAMES verilator REQUIRED)
option(PETMOCO_RTL_TRACE "Compile Verilated models with FST tracing (enable at run time with PETMOCO_FST=file.fst)" OFF)

# petmoco_read_filelist(<out-sources> <out-incdirs> <file.f>): the Verilog sources and include
# folders a file list names, as absolute paths, nested lists (`-F other.f`) expanded in place.
# Paths in a list are relative to the list's own folder (Verilator's -F rule); '#' and '//' start
# comments; `+incdir+<dir>` names an include folder.
function(petmoco_read_filelist out_sources out_incdirs filelist)
  get_filename_component(list_dir "${filelist}" DIRECTORY)
  file(STRINGS "${filelist}" lines)
  set(sources "")
  set(incdirs "")
  foreach(line IN LISTS lines)
    string(REGEX REPLACE "(#|//).*$" "" line "${line}")
    string(STRIP "${line}" line)
    if(line STREQUAL "")
      continue()
    endif()
    if(line MATCHES "^-F[ \t]+(.+)$")
      set(nested "${CMAKE_MATCH_1}")
      get_filename_component(nested "${nested}" ABSOLUTE BASE_DIR "${list_dir}")
      petmoco_read_filelist(nested_sources nested_incdirs "${nested}")
      list(APPEND sources ${nested_sources})
      list(APPEND incdirs ${nested_incdirs})
      continue()
    endif()
    if(line MATCHES "^\\+incdir\\+(.+)$")
      set(dir "${CMAKE_MATCH_1}")
      get_filename_component(dir "${dir}" ABSOLUTE BASE_DIR "${list_dir}")
      list(APPEND incdirs "${dir}")
      continue()
    endif()
    get_filename_component(line "${line}" ABSOLUTE BASE_DIR "${list_dir}")
    list(APPEND sources "${line}")
  endforeach()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${filelist}")
  set(${out_sources} "${sources}" PARENT_SCOPE)
  set(${out_incdirs} "${incdirs}" PARENT_SCOPE)
endfunction()

# petmoco_share_verilated_runtime(<model target>): verilate() compiles Verilator's runtime
# (verilated.cpp, verilated_threads.cpp, verilated_dpi.cpp, the FST writer when tracing) into every
# model, the same sources with the same definitions each time: about 10 s of compiler time per
# model. Move them out of the model into one library, petmoco_verilated_runtime, that every model
# links (all models are built with the same Verilator and the same trace setting; the library
# holds the union of what the models need).
function(petmoco_share_verilated_runtime target)
  get_target_property(sources ${target} SOURCES)
  set(runtime ${sources})
  list(FILTER runtime INCLUDE REGEX "^${VERILATOR_ROOT}/include/[^/]+\\.cpp$")
  list(FILTER sources EXCLUDE REGEX "^${VERILATOR_ROOT}/include/[^/]+\\.cpp$")
  set_property(TARGET ${target} PROPERTY SOURCES ${sources})
  if(NOT TARGET petmoco_verilated_runtime)
    add_library(petmoco_verilated_runtime STATIC ${runtime})
    set_target_properties(petmoco_verilated_runtime PROPERTIES POSITION_INDEPENDENT_CODE ON)
    if(PETMOCO_RTL_TRACE)
      set(trace 1)
    else()
      set(trace 0)
    endif()
    target_compile_definitions(petmoco_verilated_runtime PRIVATE VM_COVERAGE=0 VM_SC=0
                               VM_TRACE=${trace} VM_TRACE_FST=${trace} VM_TRACE_VCD=0)
    target_include_directories(petmoco_verilated_runtime SYSTEM PUBLIC ${VERILATOR_ROOT}/include
                               ${VERILATOR_ROOT}/include/vltstd)
    target_compile_features(petmoco_verilated_runtime PRIVATE cxx_std_11)
    find_package(Threads REQUIRED)
    target_link_libraries(petmoco_verilated_runtime PUBLIC Threads::Threads)
    set_property(GLOBAL PROPERTY PETMOCO_VERILATED_RUNTIME_SOURCES "${runtime}")
  else()
    # The union: some models need a part others do not (verilated_dpi.cpp).
    get_property(have GLOBAL PROPERTY PETMOCO_VERILATED_RUNTIME_SOURCES)
    set(missing ${runtime})
    list(REMOVE_ITEM missing ${have})
    if(missing)
      target_sources(petmoco_verilated_runtime PRIVATE ${missing})
      set_property(GLOBAL APPEND PROPERTY PETMOCO_VERILATED_RUNTIME_SOURCES ${missing})
    endif()
  endif()
  target_link_libraries(${target} PUBLIC petmoco_verilated_runtime)
endfunction()

# petmoco_verilate(TARGET <lib> TOP <module> FILELIST <file.f> [PREFIX <class>] [ARGS ...])
# One Verilated model per top, built once and shared by every test, tool and benchmark. The model
# class is V<top> unless PREFIX names another (two models of one top in a program).
function(petmoco_verilate)
  cmake_parse_arguments(PV "" "TARGET;TOP;FILELIST;PREFIX" "ARGS" ${ARGN})
  petmoco_read_filelist(absolute_sources absolute_incdirs "${PV_FILELIST}")
  if(NOT PV_PREFIX)
    set(PV_PREFIX V${PV_TOP})
  endif()
  # Sources and include folders relative to the folder verilate() runs Verilator in
  # (CMAKE_CURRENT_SOURCE_DIR): Verilator writes the source names into the model (VL_FATAL_MT
  # messages), and no path of the build machine may be compiled into a program.
  set(sources "")
  foreach(source IN LISTS absolute_sources)
    file(RELATIVE_PATH source "${CMAKE_CURRENT_SOURCE_DIR}" "${source}")
    list(APPEND sources "${source}")
  endforeach()
  set(inc_args "")
  foreach(dir IN LISTS absolute_incdirs)
    file(RELATIVE_PATH dir "${CMAKE_CURRENT_SOURCE_DIR}" "${dir}")
    list(APPEND inc_args "-I${dir}")
  endforeach()
  add_library(${PV_TARGET} STATIC)
  set(trace_args "")
  if(PETMOCO_RTL_TRACE)
    set(trace_args TRACE_FST)
    target_compile_definitions(${PV_TARGET} PUBLIC PETMOCO_RTL_TRACE=1)
  endif()
  verilate(${PV_TARGET} ${trace_args}
    PREFIX ${PV_PREFIX}
    TOP_MODULE ${PV_TOP}
    SOURCES ${sources}
    VERILATOR_ARGS --x-assign fast --x-initial unique -Wno-fatal ${inc_args} ${PV_ARGS}
    # -fno-semantic-interposition: the model is position-independent code; without it GCC may
    # not inline the model's eval functions into each other (2 % fewer instructions per cycle
    # of the bank, docs/rtl.md "Simulation speed").
    OPT_FAST -O2 -fno-semantic-interposition OPT_SLOW -O1)
  set_target_properties(${PV_TARGET} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  petmoco_share_verilated_runtime(${PV_TARGET})
  # Verilator's own headers are not -Wconversion clean: include them as system headers.
  # Nor is the model's root header (V<top>___024root.h, anonymous structs), which the harness
  # includes: the model's folder as a system folder too (-isystem wins over verilate()'s -I).
  target_include_directories(${PV_TARGET} SYSTEM PUBLIC ${VERILATOR_ROOT}/include
                             ${VERILATOR_ROOT}/include/vltstd
                             ${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/${PV_TARGET}.dir/${PV_PREFIX}.dir)
endfunction()

# petmoco_add_rtl_test(NAME <exe> SOURCES ... LIBS ...): a GoogleTest executable that drives a
# Verilated model and its reference model side by side (petmoco_add_test, labelled by its folder
# under tests/rtl).
function(petmoco_add_rtl_test)
  cmake_parse_arguments(PT "" "NAME" "SOURCES;LIBS" ${ARGN})
  petmoco_add_test(${PT_NAME} SOURCES ${PT_SOURCES} LIBS ${PT_LIBS})
endfunction()

# petmoco_add_rtl_lint(NAME <test> TOP <module> FILELIST <file.f> [ARGS ...]): verilator
# --lint-only -Wall, with the per-case waivers of rtl/lint.vlt (ARGS e.g. -GName=value).
function(petmoco_add_rtl_lint)
  cmake_parse_arguments(PL "" "NAME;TOP;FILELIST" "ARGS" ${ARGN})
  add_test(NAME ${PL_NAME}
    COMMAND ${PETMOCO_VERILATOR_WRAPPER} --lint-only -Wall --top-module ${PL_TOP} ${PL_ARGS}
            ${PROJECT_SOURCE_DIR}/rtl/lint.vlt -F ${PL_FILELIST})
  set_tests_properties(${PL_NAME} PROPERTIES LABELS "rtl;lint")
endfunction()

# petmoco_add_rtl_synth(NAME <test> TOP <module> FILELIST <file.f> [ARGS ...]): yosys synthesis
# for the Spartan-6, printing the cell counts (tools/rtl/synth.sh does the work). A synthesis takes
# 10-90 s, far longer than most tests: the high COST makes a parallel ctest start it first (on a
# fresh clone there is no CTestCostData.txt yet), so that it overlaps the short tests instead of
# running alone at the end.
function(petmoco_add_rtl_synth)
  cmake_parse_arguments(PS "" "NAME;TOP;FILELIST" "ARGS" ${ARGN})
  add_test(NAME ${PS_NAME}
    COMMAND ${PROJECT_SOURCE_DIR}/tools/rtl/synth.sh --top ${PS_TOP} --filelist ${PS_FILELIST}
            --out ${CMAKE_CURRENT_BINARY_DIR}/${PS_NAME} ${PS_ARGS})
  set_tests_properties(${PS_NAME} PROPERTIES LABELS "rtl;synth" TIMEOUT 900 COST 1000)
endfunction()

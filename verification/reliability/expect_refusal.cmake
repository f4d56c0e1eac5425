# One bad-input case: runs an executable that must refuse, and checks everything issue 8 asks:
#   - the exit code is EXIT_CODE (default 2, the InputError code) — in particular the process was
#     not killed by a signal (execute_process then reports a text such as "Segmentation fault");
#   - stderr contains EXPECT (a plain substring naming the problem) and no sanitizer report;
#   - earlier results are untouched: OUT is first filled with a copy of SEED (a good result
#     directory, or the bad input itself), every file in OUT is hashed before and after, and the
#     two listings must be identical (no file changed, none added — not even a temporary file —
#     none removed). Without SEED, OUT must not exist afterwards.
# cmake -DEXE=... -DARGS="a|b|@OUT@" -DEXPECT=... -DOUT=dir [-DSEED=dir] [-DPREPARE="cmd|arg|@OUT@/f"]
#       [-DEXIT_CODE=n] -P expect_refusal.cmake
cmake_minimum_required(VERSION 3.25) # @OUT@ stays literal (CMP0053)
if(NOT DEFINED EXIT_CODE)
  set(EXIT_CODE 2)
endif()

function(listing dir result)
  set(entries "")
  if(IS_DIRECTORY "${dir}")
    file(GLOB_RECURSE files LIST_DIRECTORIES true RELATIVE "${dir}" "${dir}/*" "${dir}/.*")
    list(REMOVE_DUPLICATES files)
    list(SORT files)
    foreach(f IN LISTS files)
      if(IS_DIRECTORY "${dir}/${f}")
        list(APPEND entries "${f}/")
      else()
        file(SHA256 "${dir}/${f}" h)
        list(APPEND entries "${f}=${h}")
      endif()
    endforeach()
  endif()
  set(${result} "${entries}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE "${OUT}")
if(SEED)
  file(COPY "${SEED}/" DESTINATION "${OUT}")
endif()
if(PREPARE)
  # e.g. damage a copied checkpoint before the run
  string(REPLACE "@OUT@" "${OUT}" PREPARE "${PREPARE}")
  string(REPLACE "|" ";" prepare_list "${PREPARE}")
  execute_process(COMMAND ${prepare_list} RESULT_VARIABLE prc)
  if(NOT prc EQUAL 0)
    message(FATAL_ERROR "preparation failed: ${prepare_list}")
  endif()
endif()
listing("${OUT}" before)

string(REPLACE "@OUT@" "${OUT}" ARGS "${ARGS}")
string(REPLACE "|" ";" arg_list "${ARGS}")
execute_process(COMMAND "${EXE}" ${arg_list} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
  TIMEOUT 120)
set(report "command: ${EXE} ${arg_list}\nexit: ${rc}\nstdout: ${out}\nstderr: ${err}")

if(NOT rc MATCHES "^[0-9]+$")
  message(FATAL_ERROR "the process did not exit normally (signal or timeout)\n${report}")
endif()
if(NOT rc EQUAL EXIT_CODE)
  message(FATAL_ERROR "expected exit code ${EXIT_CODE}\n${report}")
endif()
string(FIND "${err}" "${EXPECT}" pos)
if(pos EQUAL -1)
  message(FATAL_ERROR "the message does not contain '${EXPECT}'\n${report}")
endif()
foreach(alarm "AddressSanitizer" "runtime error:" "LeakSanitizer" "terminate called")
  string(FIND "${err}" "${alarm}" pos)
  if(NOT pos EQUAL -1)
    message(FATAL_ERROR "sanitizer or terminate report in stderr\n${report}")
  endif()
endforeach()

listing("${OUT}" after)
if(NOT SEED AND EXISTS "${OUT}")
  message(FATAL_ERROR "'${OUT}' was created although the input was refused\n${report}")
endif()
if(NOT before STREQUAL after)
  string(REPLACE ";" "\n  " b "${before}")
  string(REPLACE ";" "\n  " a "${after}")
  message(FATAL_ERROR "earlier results changed.\nbefore:\n  ${b}\nafter:\n  ${a}\n${report}")
endif()
message(STATUS "refused with exit ${rc}: ${err}")

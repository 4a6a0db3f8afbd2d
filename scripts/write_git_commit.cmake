# Run at every build (CMake target meltdem_git_commit), not only at configure time, so that
# `meltdem version`, the checkpoint's git_commit attribute and the benchmark logs name the
# commit the binary was built from; "+dirty" when tracked files differ from that commit.
# The header is rewritten only when its text changes, so an unchanged commit rebuilds nothing.
#   cmake -DSOURCE_DIR=... -DOUT=.../git_commit.hpp -P write_git_commit.cmake
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${SOURCE_DIR} OUTPUT_VARIABLE commit
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT commit)
  set(commit "unknown")
else()
  execute_process(COMMAND git diff --quiet HEAD --
    WORKING_DIRECTORY ${SOURCE_DIR} RESULT_VARIABLE dirty ERROR_QUIET)
  if(dirty EQUAL 1)
    string(APPEND commit "+dirty")
  endif()
endif()
set(text "#pragma once\n// Generated at build time by scripts/write_git_commit.cmake.\nnamespace meltdem::build {\ninline constexpr const char* kGitCommit = \"${commit}\";\n}  // namespace meltdem::build\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
else()
  set(old "")
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUT} "${text}")
endif()

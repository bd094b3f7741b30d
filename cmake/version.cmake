# Git revision baked into every run's metadata (configure time; `make` reconfigures when a commit moves it).
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE KINESCAPE_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE git_rc)
if(NOT git_rc EQUAL 0)
  set(KINESCAPE_GIT_REVISION "unknown")
endif()
execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE git_dirty OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(git_dirty)
  string(APPEND KINESCAPE_GIT_REVISION "-dirty")
endif()
# Reconfigure when a commit moves the branch, not only when HEAD switches branches (.git/HEAD names the
# branch, whose ref file is what a commit rewrites), and when the index changes (staged edits: "-dirty").
if(EXISTS ${PROJECT_SOURCE_DIR}/.git/HEAD)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/.git/HEAD)
  file(READ ${PROJECT_SOURCE_DIR}/.git/HEAD git_head)
  if(git_head MATCHES "^ref: ([^\n]+)")
    foreach(ref ${PROJECT_SOURCE_DIR}/.git/${CMAKE_MATCH_1} ${PROJECT_SOURCE_DIR}/.git/packed-refs
                ${PROJECT_SOURCE_DIR}/.git/index)
      if(EXISTS ${ref})
        set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${ref})
      endif()
    endforeach()
  endif()
endif()
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.hpp.in
               ${PROJECT_BINARY_DIR}/generated/kinescape/version.hpp @ONLY)

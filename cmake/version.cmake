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
# Engine digest: sha256 over the contents of the sources listed in cmake/engine_sources.txt (reconfigured
# whenever one of them changes), so a stored run made by other engine code is never taken for a current one.
file(STRINGS ${PROJECT_SOURCE_DIR}/cmake/engine_sources.txt engine_entries REGEX "^[^#]")
set(engine_files "")
foreach(entry IN LISTS engine_entries)
  if(IS_DIRECTORY ${PROJECT_SOURCE_DIR}/${entry})
    file(GLOB_RECURSE found CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${entry}/*)
    list(APPEND engine_files ${found})
  else()
    list(APPEND engine_files ${PROJECT_SOURCE_DIR}/${entry})
  endif()
endforeach()
list(SORT engine_files)
set(engine_text "")
foreach(f IN LISTS engine_files)
  file(SHA256 ${f} h)
  file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${f})
  string(APPEND engine_text "${h}  ${rel}\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${f})
endforeach()
string(SHA256 engine_hash "${engine_text}")
string(SUBSTRING ${engine_hash} 0 16 KINESCAPE_ENGINE_DIGEST)
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.hpp.in
               ${PROJECT_BINARY_DIR}/generated/kinescape/version.hpp @ONLY)

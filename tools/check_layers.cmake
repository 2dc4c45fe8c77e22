# The host's layer order, enforced (docs/architecture.md, "Layers"):
#
#   cmake -D ZRAK_ROOT=<repository> -P tools/check_layers.cmake
#
# Fails, naming the file and line, when a file in host/<layer>/ includes a header of a layer
# above its own, or when the includes between host/ files form a cycle. Every build runs it
# (target zrak_layers); tests/cli runs it on a copy with an include planted upward and with
# a cycle planted, and expects each to fail.
cmake_minimum_required(VERSION 3.20)
if(NOT ZRAK_ROOT)
  message(FATAL_ERROR "check_layers: pass -D ZRAK_ROOT=<repository>")
endif()

# Bottom first. A layer may include its own headers and those of the layers before it.
set(layers core scene anim animated accel device cl render)

list(JOIN layers " < " order)

file(GLOB_RECURSE files RELATIVE ${ZRAK_ROOT} ${ZRAK_ROOT}/host/*.h ${ZRAK_ROOT}/host/*.cpp)
list(SORT files)
set(errors "")
set(edges "")  # "from>to" for host files, for the cycle check
foreach(file IN LISTS files)
  string(REGEX MATCH "^host/([^/]+)/" _ "${file}")
  set(layer "${CMAKE_MATCH_1}")
  list(FIND layers "${layer}" rank)
  if(rank LESS 0)
    string(APPEND errors "${file}: folder host/${layer}/ is in no layer (tools/check_layers.cmake lists them)\n")
    continue()
  endif()
  file(STRINGS ${ZRAK_ROOT}/${file} lines)
  set(number 0)
  foreach(line IN LISTS lines)
    math(EXPR number "${number} + 1")
    if(line MATCHES "^[ \t]*#[ \t]*include[ \t]*\"(host/([^/]+)/[^\"]+)\"")
      set(target "${CMAKE_MATCH_1}")
      set(target_layer "${CMAKE_MATCH_2}")
      list(FIND layers "${target_layer}" target_rank)
      if(target_rank GREATER rank)
        string(APPEND errors "${file}:${number}: includes ${target}: layer '${layer}' may use only the layers below it (${order})\n")
      endif()
      if(EXISTS ${ZRAK_ROOT}/${target})
        list(APPEND edges "${file}>${target}")
      endif()
    endif()
  endforeach()
endforeach()

# Cycles: peel off files that include no remaining file (Kahn's algorithm); what is left
# when nothing more peels off lies on or behind a cycle.
set(remaining ${files})
set(changed TRUE)
while(changed)
  set(changed FALSE)
  set(sinks "")
  foreach(file IN LISTS remaining)
    set(is_sink TRUE)
    foreach(edge IN LISTS edges)
      if(edge MATCHES "^${file}>(.*)$")
        list(FIND remaining "${CMAKE_MATCH_1}" at)
        if(at GREATER_EQUAL 0)
          set(is_sink FALSE)
          break()
        endif()
      endif()
    endforeach()
    if(is_sink)
      list(APPEND sinks ${file})
    endif()
  endforeach()
  if(sinks)
    list(REMOVE_ITEM remaining ${sinks})
    set(changed TRUE)
  endif()
endwhile()
if(remaining)
  list(JOIN remaining ", " stuck)
  string(APPEND errors "include cycle among: ${stuck}\n")
endif()

if(errors)
  message(NOTICE "${errors}")  # as is, one line each (FATAL_ERROR would wrap them)
  message(FATAL_ERROR "check_layers: the host's layers are out of order (docs/architecture.md, \"Layers\")")
endif()
list(LENGTH files count)
list(LENGTH edges edge_count)
message(STATUS "check_layers: ${count} host files, ${edge_count} includes between them: layers in order, no cycle")

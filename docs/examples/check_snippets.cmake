# cmake -P script (CTest docs.user_guide_snippets_compile): every ```cpp
# block of the documents DOCS must be an excerpt of one of the example
# sources EXAMPLES, which CTest compiles and runs, so a snippet cannot drift
# from code that builds and does what the text says.
#
#   cmake -DDOCS="a.md|b.md" -DEXAMPLES="x.cpp|y.cpp" -P check_snippets.cmake
#
# Excerpt: the block's lines appear verbatim and consecutively in one
# example. A line whose text starts with "// ..." elides: it stands for any
# number of lines (none included), so a snippet may skip the parts the text
# says it skips; the pieces between elisions must appear in order.
#
# Lists are split on "|" (";" would be split by add_test), and nothing here
# turns file text into a CMake list: C++ is full of ";", so all matching is
# string(FIND) on whole strings.
cmake_minimum_required(VERSION 3.25)

# The block's pieces between elision lines, each ending with a newline,
# joined by ELIDE_MARK (a control character no C++ source contains).
string(ASCII 1 ELIDE_MARK)
function(elide_pieces block out)
  set(marked "")
  while(NOT block STREQUAL "")
    string(FIND "${block}" "\n" nl)
    string(SUBSTRING "${block}" 0 ${nl} line)
    math(EXPR nl "${nl} + 1")
    string(SUBSTRING "${block}" ${nl} -1 block)
    if(line MATCHES "^[ \t]*// \\.\\.\\.")
      string(APPEND marked "${ELIDE_MARK}")
    else()
      string(APPEND marked "${line}\n")
    endif()
  endwhile()
  set(${out} "${marked}" PARENT_SCOPE)
endfunction()

# ok = TRUE when every piece of `marked` occurs in `source`, in order, each
# starting at the beginning of a line.
function(is_excerpt marked source ok)
  set(rest "\n${source}")
  set(${ok} TRUE PARENT_SCOPE)
  while(NOT marked STREQUAL "")
    string(FIND "${marked}" "${ELIDE_MARK}" cut)
    if(cut EQUAL -1)
      set(piece "${marked}")
      set(marked "")
    else()
      string(SUBSTRING "${marked}" 0 ${cut} piece)
      math(EXPR after "${cut} + 1")
      string(SUBSTRING "${marked}" ${after} -1 marked)
    endif()
    if(piece STREQUAL "")
      continue()
    endif()
    string(FIND "${rest}" "\n${piece}" at)
    if(at EQUAL -1)
      set(${ok} FALSE PARENT_SCOPE)
      return()
    endif()
    string(LENGTH "${piece}" n)
    math(EXPR at "${at} + ${n}")  # at the piece's last newline: the next piece starts after it
    string(SUBSTRING "${rest}" ${at} -1 rest)
  endwhile()
endfunction()

# The first line of `block` (elisions aside) found in no example, to say
# where the snippet drifted.
function(first_unknown_line block sources out)
  set(${out} "" PARENT_SCOPE)
  while(NOT block STREQUAL "")
    string(FIND "${block}" "\n" nl)
    string(SUBSTRING "${block}" 0 ${nl} line)
    math(EXPR nl "${nl} + 1")
    string(SUBSTRING "${block}" ${nl} -1 block)
    if(line MATCHES "^[ \t]*// \\.\\.\\." OR line STREQUAL "")
      continue()
    endif()
    string(FIND "${sources}" "\n${line}\n" at)
    if(at EQUAL -1)
      set(${out} "${line}" PARENT_SCOPE)
      return()
    endif()
  endwhile()
endfunction()

string(REPLACE "|" ";" docs "${DOCS}")
string(REPLACE "|" ";" examples "${EXAMPLES}")
set(all_sources "\n")
foreach(example IN LISTS examples)
  file(READ "${example}" text)
  string(APPEND all_sources "${text}\n")
endforeach()

set(failures 0)
foreach(doc IN LISTS docs)
  file(READ "${doc}" text)
  set(blocks 0)
  set(line_no 1)
  while(TRUE)
    string(FIND "${text}" "```cpp\n" open)
    if(open EQUAL -1)
      break()
    endif()
    string(SUBSTRING "${text}" 0 ${open} before)
    string(REGEX MATCHALL "\n" newlines "${before}")
    list(LENGTH newlines n)
    math(EXPR line_no "${line_no} + ${n}")
    math(EXPR open "${open} + 7")
    string(SUBSTRING "${text}" ${open} -1 text)
    string(FIND "${text}" "\n```" close)
    if(close EQUAL -1)
      message(FATAL_ERROR "${doc}:${line_no}: the cpp block is not closed")
    endif()
    math(EXPR close "${close} + 1")
    string(SUBSTRING "${text}" 0 ${close} block)
    string(SUBSTRING "${text}" ${close} -1 text)
    math(EXPR blocks "${blocks} + 1")

    elide_pieces("${block}" marked)
    set(found "")
    foreach(example IN LISTS examples)
      file(READ "${example}" source)
      is_excerpt("${marked}" "${source}" ok)
      if(ok)
        set(found "${example}")
        break()
      endif()
    endforeach()
    if(NOT found STREQUAL "")
      message("${doc}:${line_no}: excerpt of ${found}")
    else()
      math(EXPR failures "${failures} + 1")
      first_unknown_line("${block}" "${all_sources}" unknown)
      if(unknown STREQUAL "")
        set(why "every line is in an example, but not as one excerpt in this order")
      else()
        set(why "first line found in no example:\n    ${unknown}")
      endif()
      string(REPLACE "|" "\n    " listed "${EXAMPLES}")
      message("${doc}:${line_no}: the cpp block is not an excerpt of a compiled example (${why})\n"
              "  make it a verbatim excerpt (\"// ...\" lines elide) of one of:\n    ${listed}")
    endif()
    # The block's own lines, for the next block's line number.
    string(REGEX MATCHALL "\n" newlines "${block}")
    list(LENGTH newlines n)
    math(EXPR line_no "${line_no} + ${n} + 1")
  endwhile()
  if(blocks EQUAL 0)
    math(EXPR failures "${failures} + 1")
    message("${doc}: no cpp block found (a document listed here has snippets to check)")
  endif()
endforeach()

if(failures GREATER 0)
  message(FATAL_ERROR "${failures} snippet(s) drifted from the compiled examples")
endif()
message("every cpp snippet is an excerpt of a compiled example")

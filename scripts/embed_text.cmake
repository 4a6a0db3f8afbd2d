# cmake -DIN=FILE -DOUT=HEADER -DNAME=IDENT -P embed_text.cmake
# Writes HEADER, a C++ header holding FILE's text as `inline constexpr std::string_view
# IDENT`; the file is rewritten only when its text changed, so nothing rebuilds for nothing.
file(READ "${IN}" text)
string(FIND "${text}" ")meltdem_text\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${IN} contains the raw-string delimiter )meltdem_text\"")
endif()
file(WRITE "${OUT}.tmp" "#pragma once\n// Generated from ${IN} by scripts/embed_text.cmake: do not edit.\n#include <string_view>\n\ninline constexpr std::string_view ${NAME} = R\"meltdem_text(${text})meltdem_text\";\n")
file(COPY_FILE "${OUT}.tmp" "${OUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUT}.tmp")

# interface_hash.normalize: what counts in a hashed header (QplanInterfaceHash.cmake).
#   cmake -DSCRATCH=<folder> -P normalize.cmake
# Pairs of header texts that must strip to the same text (comments, blank
# lines, layout) or to different texts (code, literals, directives), and the
# #include lines the closure follows.
cmake_minimum_required(VERSION 3.22)
include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/QplanInterfaceHash.cmake)
if(NOT SCRATCH)
  message(FATAL_ERROR "usage: cmake -DSCRATCH=<folder> -P normalize.cmake")
endif()
file(REMOVE_RECURSE "${SCRATCH}")
set(failures 0)
set(case 0)

function(stripped out_var out_includes text)
  math(EXPR n "${case} + 1")
  set(case ${n} PARENT_SCOPE)
  set(file "${SCRATCH}/case${n}.hpp")
  file(WRITE "${file}" "${text}")
  _qplan_strip_header(result includes "${file}")
  set(${out_var} "${result}" PARENT_SCOPE)
  set(${out_includes} "${includes}" PARENT_SCOPE)
endfunction()

# Functions, not macros: a macro would evaluate the escapes in its arguments again.
function(expect_same a b)
  stripped(sa ia "${a}")
  stripped(sb ib "${b}")
  if(NOT sa STREQUAL sb)
    message(SEND_ERROR "should hash the same:\n[${a}]\n[${b}]\nstripped:\n[${sa}]\n[${sb}]")
    math(EXPR failures "${failures} + 1")
  endif()
  set(case ${case} PARENT_SCOPE)
  set(failures ${failures} PARENT_SCOPE)
endfunction()

function(expect_different a b)
  stripped(sa ia "${a}")
  stripped(sb ib "${b}")
  if(sa STREQUAL sb)
    message(SEND_ERROR "should hash differently:\n[${a}]\n[${b}]\nboth strip to:\n[${sa}]")
    math(EXPR failures "${failures} + 1")
  endif()
  set(case ${case} PARENT_SCOPE)
  set(failures ${failures} PARENT_SCOPE)
endfunction()

# Comments, blank lines and layout do not count.
expect_same("struct S {\n  int a;  // the a\n};\n" "struct S {\n  int a;\n};\n")
expect_same("/// Doc.\n/** Block\n * doc. */\nstruct S {};\n" "struct S {};\n")
expect_same("struct S {\n\n\n  int a;\n\n};\n" "struct S { int a; };")
expect_same("int f(int a,\n      int b);\n" "int f(int a, int b);\n")
expect_same("int f( int a , int b );" "int f(int a, int b);")
expect_same("int a; // a comment \\\n continued by a splice\nint b;" "int a;\nint b;")
expect_same("int a = 1'000; // it's\n" "int a = 1'000;\n")
expect_same("#include \"qplan/a.hpp\"  // why\n#include <vector>\n"
            "#include \"qplan/a.hpp\"\n\n#include <vector>\n")
expect_same("inline int x = 1; /* a\n block */ int y;" "inline int x = 1; int y;")
# Code counts.
expect_different("struct S { int a; };" "struct S { int a; int b; };")
expect_different("struct S { int a; };" "struct S { long a; };")
expect_different("int ab;" "int a b;")
# Literals count byte for byte, comment markers in them included.
expect_different("const char* s = \"a // b\";" "const char* s = \"a // c\";")
expect_different("const char* s = \"/* x */\";" "const char* s = \"\";")
expect_different("const char* s = \"a  b\";" "const char* s = \"a b\";")
expect_different("const char* s = \"say \\\"// hi\\\"\"; int a;"
                 "const char* s = \"say \\\"// hi\\\"\"; int b;")
expect_different("char c = '\"'; int a;" "char c = '\"'; int b;")
expect_different("char c = '/'; int a;" "char c = '*'; int a;")
expect_different("auto s = R\"x(// not a comment )\" )x\";"
                 "auto s = R\"x(// not a comment! )\" )x\";")
expect_same("auto s = R\"x(// kept )x\"; // dropped\n" "auto s = R\"x(// kept )x\";\n")
# Directives keep their lines; "F (x)" is not "F(x)" in a #define.
expect_different("#define F (x)\n" "#define F(x)\n")
expect_different("#define A 1\nint x;\n" "#define A 1 int x;\n")
expect_same("#define A 1 \\\n  + 2\n" "#define A 1 + 2\n")

# The includes the closure follows: not commented-out ones.
stripped(text includes
  "#include \"qplan/a.hpp\" // \"qplan/b.hpp\"\n// #include \"qplan/c.hpp\"\n/* #include \"qplan/d.hpp\" */\n  #  include \"qplan/e.hpp\"\n#include <qplan/f.hpp>\nconst char* s = \"#include \\\"qplan/g.hpp\\\"\";\n")
if(NOT includes STREQUAL "qplan/a.hpp;qplan/e.hpp;qplan/f.hpp")
  message(SEND_ERROR "includes found: '${includes}', expected qplan/a.hpp;qplan/e.hpp;qplan/f.hpp")
  math(EXPR failures "${failures} + 1")
endif()

if(failures GREATER 0)
  message(FATAL_ERROR "interface_hash.normalize: ${failures} of ${case} cases failed")
endif()
message(STATUS "interface_hash.normalize: ${case} headers stripped as expected")

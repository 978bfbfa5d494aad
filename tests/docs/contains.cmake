# cmake -DDOC=page.md -DSNIPPET=file -P contains.cmake: fails unless the page shows the file
# verbatim (so the documented example is the one the test suite compiles and runs).
file(READ ${DOC} doc)
file(READ ${SNIPPET} snippet)
string(FIND "${doc}" "${snippet}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "${DOC} does not show ${SNIPPET} verbatim: copy the file into the page")
endif()

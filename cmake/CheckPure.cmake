# Fails when a pure library's file includes LCM, reads a clock or reads the environment.
# Called by mbot_component at build time: -DLIST=file (the files, ;-separated) -DSTAMP=file
# -DLIB=name.
file(READ ${LIST} files)
set(bad "")
foreach(f ${files})
  file(STRINGS ${f} hits REGEX
       "#[ \t]*include[ \t]*[<\"](lcm/|mbot_lcm_msgs/)|(steady|system|high_resolution)_clock::now|getenv[ \t]*\\(")
  foreach(h ${hits})
    string(STRIP "${h}" h)
    string(APPEND bad "\n  ${f}: ${h}")
  endforeach()
endforeach()
if(bad)
  message(FATAL_ERROR "${LIB} is a pure library (no LCM, clock or environment: pass them in from a "
                      "*_main.cpp or put the code in a *_lcm.cpp file):${bad}")
endif()
file(WRITE ${STAMP} "pure\n")

# Bounds every count in the lcm-gen C++ decoders before anything is allocated from it.
# lcm-gen (1.4) resizes a variable-length array to the count read from the message before it checks
# that the bytes are there (a message claiming 2^31 ranges allocates gigabytes, a negative count
# throws std::length_error out of the decoder) and takes a string's length <= 0 as a huge one.
# Every element of an array takes at least one byte on the wire and a string's length counts its
# terminating zero, so: count < 0 or count > bytes left -> -1 (not decodable); length < 1 -> -1.
# Usage: cmake -DGEN_DIR=<dir with mbot_lcm_msgs/*.hpp> -P bound_decoders.cmake
file(GLOB headers "${GEN_DIR}/mbot_lcm_msgs/*.hpp")
set(patched 0)
foreach(h ${headers})
  file(READ "${h}" text)
  if(text MATCHES "mbot: decoders bounded")
    continue()
  endif()
  string(REGEX REPLACE
         "([ \t]*)(this->[A-Za-z0-9_]+(\\[a[0-9]+\\])*)\\.resize\\(this->([A-Za-z0-9_]+)\\);"
         "\\1if (this->\\4 < 0 || this->\\4 > maxlen - pos) return -1;  // bounded\n\\1\\2.resize(this->\\4);"
         text "${text}")
  string(REGEX REPLACE "if\\(__([A-Za-z0-9_]+)_len__ > maxlen - pos\\) return -1;"
         "if(__\\1_len__ < 1 || __\\1_len__ > maxlen - pos) return -1;" text "${text}")
  # every resize must now be guarded, or a new lcm-gen wrote something this script does not know
  string(REGEX MATCHALL "\\.resize\\(" resizes "${text}")
  string(REGEX MATCHALL "// bounded\n" guarded "${text}")
  list(LENGTH resizes n_resize)
  list(LENGTH guarded n_guarded)
  if(NOT n_resize EQUAL n_guarded)
    message(FATAL_ERROR "${h}: ${n_resize} resizes, ${n_guarded} bounded: update bound_decoders.cmake")
  endif()
  file(WRITE "${h}" "// mbot: decoders bounded (lcmtypes/bound_decoders.cmake)\n${text}")
  math(EXPR patched "${patched} + 1")
endforeach()
message(STATUS "bound_decoders: ${patched} headers bounded")

// python3's interpreter embedded in a position-independent program of our own: the Python
// tests of a ThreadSanitizer build run in it, since Debian's python3 is not position-
// independent and ThreadSanitizer's memory layout needs a program that is.
#include <Python.h>

// As in every program linking crisp's DDS (firmware_loop/src/dds/participant.cpp): the crisp
// module's Cyclone DDS threads synchronise with atomics ThreadSanitizer cannot see.
extern "C" const char* __tsan_default_suppressions() { return "race:libddsc.so\n"; }

int main(int argc, char** argv) { return Py_BytesMain(argc, argv); }

#pragma once
// The crisp command line, without CLI11 in the header: main() alone is the binary, and the
// app compiles with the subcommands, whose batches parse CLI11 already.
namespace crisp::cli {

// Parses argv and runs the subcommand; returns the exit status. version and git_commit are
// what --version prints (main() has them from the header generated at each build).
int runCrisp(int argc, char** argv, const char* version, const char* git_commit);

}  // namespace crisp::cli

#pragma once
// The command-line front end: parses arguments, runs a command, maps the
// outcome to an ExitCode. Only this layer prints.
namespace cfcert::cli {

int run(int argc, char** argv);

}  // namespace cfcert::cli

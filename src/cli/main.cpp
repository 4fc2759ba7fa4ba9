#include "commands.hpp"

int main(int argc, char** argv) { return cfcert::cli::run(argc, argv); }

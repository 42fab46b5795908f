// gaia-client: the command-line client of the GAIA avatar service (client_cli.h, docs/client.md).
#include <string>
#include <vector>

#include "client/client_cli.h"

int main(int argc, char** argv) {
  return gaia::client::RunClient(std::vector<std::string>(argv + 1, argv + argc));
}

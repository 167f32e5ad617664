// vireo-agent: parses the command line and hands over to runtime::Agent.
#include <cstdio>
#include <exception>

#include "protocol/auth.h"
#include "runtime/agent.h"
#include "runtime/options.h"
#include "tools/guarded_main.h"

static int run(int argc, char** argv) {
  using namespace vireo;
  auto parsed = runtime::parse_agent_options(argc, argv, VIREO_VERSION);
  if (!parsed.options) {
    std::fputs(parsed.text.c_str(), parsed.exit_code ? stderr : stdout);
    return parsed.exit_code;
  }
  const runtime::AgentOptions& o = *parsed.options;
  if (o.gen_key) {
    auto key = protocol::generate_key_file(*o.gen_key);
    if (!key) {
      std::fprintf(stderr, "vireo-agent: %s\n", key.error().c_str());
      return 1;
    }
    std::printf("wrote a new key to %s (mode 0600); give the same file to the ground station\n",
                o.gen_key->c_str());
    return 0;
  }
  std::optional<protocol::Key> key;
  if (!o.no_link) {
    auto loaded = protocol::load_key_file(o.key_file);
    if (!loaded) {
      std::fprintf(stderr, "vireo-agent: %s\n", loaded.error().c_str());
      return 2;
    }
    key = loaded.value();
  }
  runtime::Agent agent(o, key);
  return agent.run();
}

int main(int argc, char** argv) {
  return vireo::tools::guarded_main("vireo-agent", run, argc, argv);
}

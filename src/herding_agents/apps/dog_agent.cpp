#include "herding_agents/agent_main.hpp"

int main(int argc, char** argv) { return herding_agents::dog_agent_main(argc, argv); }

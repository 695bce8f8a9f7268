// The bodies of the dog_agent and sheep_agent executables, as library functions so a custom
// executable (e.g. one that links extra strategies in) is a three-line main().
#pragma once

namespace herding_agents {

// dog_agent --config agent.yaml --robot-id ID [--strategy NAME] [--plugin LIB]...
int dog_agent_main(int argc, char** argv);
// sheep_agent --config agent.yaml --robot-ids ID[,ID...] [--model NAME] [--plugin LIB]...
int sheep_agent_main(int argc, char** argv);

}  // namespace herding_agents

# maxinfo::deep_agents: sac, maxinfosac, eps-maxinfosac, sac-intrinsic (one file each) on the
# shared SacLearner and InformationBonus, and the agent registry.
maxinfo_add_module(deep_agents COMPONENT deep
  SOURCES archive.cpp sac.cpp information_bonus.cpp bonus_sac_agent.cpp maxinfosac.cpp
          eps_maxinfosac.cpp sac_intrinsic.cpp registry.cpp
  PUBLIC maxinfo::deep_nets Eigen3::Eigen yaml-cpp)
if(MAXINFO_TORCH_PCH)
  target_precompile_headers(maxinfo_deep_agents REUSE_FROM maxinfo_deep_nets)
endif()

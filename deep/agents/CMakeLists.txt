# maxinfo::deep_agents: sac, maxinfosac, eps-maxinfosac, sac-intrinsic, redq, maxinforedq, droq,
# maxinfodroq, oac, maxinfooac (one file each) on the
# shared SacLearner and WeightedBonus, the bonuses (bonus_*.cpp, one file each) and the two
# registries.
maxinfo_add_module(deep_agents COMPONENT deep
  SOURCES archive.cpp sac.cpp weighted_bonus.cpp bonus_sac_agent.cpp maxinfosac.cpp
          eps_maxinfosac.cpp sac_intrinsic.cpp registry.cpp bonus_registry.cpp
          bonus_information_gain.cpp bonus_disagreement.cpp bonus_curiosity.cpp bonus_rnd.cpp
          bonus_rnd_disagreement.cpp redq.cpp maxinforedq.cpp droq.cpp maxinfodroq.cpp oac.cpp
          maxinfooac.cpp
  PUBLIC maxinfo::deep_nets Eigen3::Eigen yaml-cpp)
if(MAXINFO_TORCH_PCH)
  target_precompile_headers(maxinfo_deep_agents REUSE_FROM maxinfo_deep_nets)
endif()

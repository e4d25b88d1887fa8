# tests of core/src/graph (and of parameters.cpp, whose parsing the graph check is built on).
# They link the layers below the runtime only, so that they build while the runtime is changing.
set(PLEXUS_GRAPH_TEST_LIBRARIES
  plexus_base plexus_graph plexus_msgs tinyxml2::tinyxml2 fastcdr fastrtps)

plexus_test(graph_spec_test SOURCES graph_spec_test.cpp
  LIBRARIES ${PLEXUS_GRAPH_TEST_LIBRARIES})
plexus_test(graph_parameters_test SOURCES parameters_test.cpp
  LIBRARIES ${PLEXUS_GRAPH_TEST_LIBRARIES})
plexus_test(graph_text_distance_test SOURCES text_distance_test.cpp
  LIBRARIES ${PLEXUS_GRAPH_TEST_LIBRARIES})
plexus_test(graph_xml_test SOURCES graph_xml_test.cpp
  LIBRARIES ${PLEXUS_GRAPH_TEST_LIBRARIES})
plexus_test(graph_validator_test SOURCES validator_test.cpp
  LIBRARIES ${PLEXUS_GRAPH_TEST_LIBRARIES})

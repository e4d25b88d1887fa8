# tests of core/src/graph

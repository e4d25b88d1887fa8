# tests of core/src/runtime

# tests of core/src/reflect

# SDK tests: install to a temporary prefix, build plugins against it (issue 3).

# Tests of core/src/monitor (the DDS tools' library), one executable per source.

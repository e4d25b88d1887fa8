# Tests of core/src/reflect.

# Compiled by fastddsgen as well, so that the generic codec is checked against generated code.
plexus_add_idl(reflect_test_msgs FILES reflect_test.idl PREFIX reflect_test)

plexus_test(plexus_reflect_test
  SOURCES
    type_test.cpp
    idl_parser_test.cpp
    cdr_decoder_test.cpp
    fields_test.cpp
    idl_writer_test.cpp
    value_text_test.cpp
    key_hash_test.cpp
    md5_test.cpp
    utf8_test.cpp
  LIBRARIES plexus_reflect reflect_test_msgs
            fastrtps)  # key_hash_test and md5_test compare with Fast DDS' own key hashes and MD5

vireo_test(protocol_codec_test SOURCES codec_test.cpp DEPS vireo::protocol LABELS unit)
vireo_test(protocol_auth_test SOURCES auth_test.cpp DEPS vireo::protocol OpenSSL::Crypto GTest::gmock
           LABELS unit)
vireo_test(protocol_replay_test SOURCES replay_test.cpp DEPS vireo::protocol LABELS unit)
vireo_test(protocol_chunking_test SOURCES chunking_test.cpp DEPS vireo::protocol LABELS unit)
vireo_test(protocol_commands_test SOURCES commands_test.cpp DEPS vireo::protocol LABELS unit)
vireo_test(protocol_stats_test SOURCES stats_test.cpp DEPS vireo::protocol LABELS unit)
vireo_test(protocol_fuzz_test SOURCES fuzz_test.cpp DEPS vireo::protocol LABELS unit)
vireo_test(protocol_thumbnail_test SOURCES thumbnail_test.cpp DEPS vireo::protocol LABELS unit)
vireo_test(protocol_controller_file_test SOURCES controller_file_test.cpp DEPS vireo::protocol
           LABELS unit)

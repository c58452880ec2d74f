# The recogniser's figures (issue 18): command error rate clean and at
# 10 dB SNR, false commands per minute of unrelated speech, real-time
# factor on one core, latency from the end of an utterance to its command,
# on a corpus generated with espeak-ng and sox. Figures: docs/performance.md.
add_executable(bench_speech speech_bench.cpp)
target_link_libraries(bench_speech PRIVATE director::speech director::io director::controller
                      director::core nlohmann_json::nlohmann_json)
director_apply_warnings(bench_speech)

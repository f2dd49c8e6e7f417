# The server's tests. protocol_test needs no sockets; server_test runs a real server on an
# ephemeral loopback port in-process and talks to it with a real Beast WebSocket client (the one
# other Beast file of the project, heavy to compile: keep the client in it).
huddle_add_test(server_protocol_test SOURCES protocol_test.cpp LIBS huddle_server
                nlohmann_json::nlohmann_json)
huddle_add_test(server_login_guard_test SOURCES login_guard_test.cpp LIBS huddle_server)
# Under ThreadSanitizer (TSAN): the match's thread, the compiler's and two I/O lanes serving
# several clients, up to a stop from another thread; none that times the server (TSan slows it).
huddle_add_test(server_test SLOW SOURCES server_test.cpp LIBS huddle_server nlohmann_json::nlohmann_json
                TSAN ServerTest.BadInputGetsAnErrorWhileTheMatchAndOtherClientsCarryOn
                     ServerTest.OneTicksEventsArriveInOneMessage
                     ServerTest.AValidUploadTakesEffectOnResume
                     ServerTest.StoppingLeavesACompleteLogAndClosesViewersGoingAway)
# The HTTP side against hostile clients; some tests run the real executable as a child process.
# Under ThreadSanitizer: the connection limits that every lane counts against.
huddle_add_test(server_http_hardening_test SLOW SOURCES http_hardening_test.cpp LIBS huddle_server
                nlohmann_json::nlohmann_json
                TSAN HttpHardeningTest.OneAddressGetsAtMostItsConnectionsAndThenA503
                     HttpHardeningTest.TheViewerCapAnswers503WithTheReason)
if(TARGET huddle)
  add_dependencies(server_http_hardening_test huddle)
endif()
# What one client can no longer do to the match and to the others (the hardening of the coach
# commands and the WebSocket); the same fixture, so Beast again.
huddle_add_test(server_coach_hardening_test SLOW SOURCES coach_hardening_test.cpp LIBS huddle_server
                nlohmann_json::nlohmann_json
                # Under ThreadSanitizer: an upload compiled beside the match, two coaches of a team
                # (not the upload burst: it counts on the server reading faster than TSan lets it).
                TSAN ServerHardeningTest.ASecondUploadWhileOneIsPendingIsBusy
                     ServerHardeningTest.ASecondCoachOfATeamCoachesTooAndTheFirstIsTold)

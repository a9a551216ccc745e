#pragma once
// The fingerprint of every source of this drumdem binary and the compiler's flags (what a study
// point's measurement records as made by: app/study_command.cpp). Its value is generated at each
// build into build_fingerprint.cpp (cmake/EngineFingerprint.cmake), so that an edit, which changes
// it, recompiles that one line instead of what reads it.
namespace drumdem {
extern const char* const build_fingerprint;
}

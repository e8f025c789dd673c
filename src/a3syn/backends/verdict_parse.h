#pragma once
// Reading a vision-language model's answer to "does the image match the prompt?" as a Verdict:
// models wrap the JSON in code fences or prose, write True / "yes", or answer in words.
#include <string>

#include "a3syn/pipeline/model_backends.h"

namespace a3syn {

//! Finds {"is_valid": ...} (also "valid"; true / false / "yes" / "no" / 1 / 0, any case, Python
//! style too) inside the text, or a bare yes / no / true / false answer. The reason is the
//! answer's "reason" when it gives one, else the text. An answer it cannot read is an invalid
//! Verdict whose reason says so, never an exception.
Verdict parse_verdict(const std::string& answer);

}  // namespace a3syn

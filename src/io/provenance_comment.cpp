#include "io/provenance_comment.hpp"

#include <fmt/format.h>

namespace chuteflow::io {

namespace {
constexpr std::string_view kWritten = "# written by chuteflow ";
constexpr std::string_view kFlags = "# flags: ";

// The line of `text` that starts with `head`, without it (the last such line: a config
// written again keeps one comment, but a hand-edited one may hold two).
std::optional<std::string_view> line_after(std::string_view text, std::string_view head) {
    std::optional<std::string_view> found;
    for (std::size_t at = 0; at < text.size();) {
        std::size_t end = text.find('\n', at);
        if (end == std::string_view::npos) end = text.size();
        const std::string_view line = text.substr(at, end - at);
        if (line.starts_with(head)) found = line.substr(head.size());
        at = end + 1;
    }
    return found;
}
} // namespace

std::string provenance_comment(const Provenance& p) {
    return fmt::format("\n{}{} (commit {}), {}, ISA {}\n{}{}\n", kWritten, p.version, p.commit,
                       p.compiler, p.isa, kFlags, p.flags);
}

std::optional<Provenance> provenance_from_comment(std::string_view text) {
    const auto written = line_after(text, kWritten);
    const auto flags = line_after(text, kFlags);
    if (!written || !flags) return std::nullopt;
    // "V (commit C), COMPILER, ISA I": the compiler is what lies between the commit's
    // closing "), " and the last ", ISA ".
    const std::string_view w = *written;
    const std::size_t open = w.find(" (commit "), close = w.find("), ", open);
    const std::size_t isa = w.rfind(", ISA ");
    if (open == std::string_view::npos || close == std::string_view::npos ||
        isa == std::string_view::npos || isa < close)
        return std::nullopt;
    Provenance p;
    p.version = w.substr(0, open);
    p.commit = w.substr(open + 9, close - open - 9);
    p.compiler = w.substr(close + 3, isa - close - 3);
    p.isa = w.substr(isa + 6);
    p.flags = *flags;
    return p;
}

} // namespace chuteflow::io

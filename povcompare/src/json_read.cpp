#include "json_read.hpp"

#include "table.hpp"

#include <stdexcept>

namespace pc {

Json parse_json(const std::string &path)
{
    try {
        return Json::parse(read_file(path));
    } catch (const Json::parse_error &e) {
        // e.what() opens with the library's "[json.exception.parse_error.N] "
        std::string m = e.what();
        size_t k = m.find("] ");
        throw std::runtime_error(path + ": invalid JSON at byte " + std::to_string(e.byte) + ": " +
                                 (k == std::string::npos ? m : m.substr(k + 2)));
    }
}

double json_double(const Json &o, const char *k, double dflt)
{
    auto it = o.find(k);
    return it != o.end() && it->is_number() ? it->get<double>() : dflt;
}

std::string json_text(const Json &o, const char *k)
{
    auto it = o.find(k);
    return it != o.end() && it->is_string() ? it->get<std::string>() : std::string();
}

} // namespace pc

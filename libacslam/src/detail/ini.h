// SPDX-License-Identifier: BSD-3-Clause
/** @file ini.h
 * @brief Private helpers to read, write and validate INI options with clear errors.
 */
#pragma once

#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/core/bits_math.h>

#include <mrpt/typemeta/TEnumType.h>

#include <array>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace acslam::detail
{
/** A path from an INI file: relative ones are taken from `baseDir` (the INI's folder). */
inline std::string resolvePath(const std::string& path, const std::string& baseDir)
{
    if (path.empty() || path.front() == '/') return path;
    return baseDir + "/" + path;
}

/** Throws std::invalid_argument "[section] key = value: why" unless `ok`. */
template <typename T, typename Key, typename Why>
void requireKey(bool ok, const std::string& section, const Key& key, const T& value, const Why& why)
{
    if (ok) return;  // nothing built when the check passes (the filter checks every step)
    std::ostringstream o;
    o << "INI [" << section << "] " << key << " = ";
    if constexpr (std::is_same_v<T, bool>)
        o << (value ? "true" : "false");
    else if constexpr (std::is_enum_v<T>)
        o << mrpt::typemeta::TEnumType<T>::value2name(value);
    else
        o << value;
    o << ": " << why;
    throw std::invalid_argument(o.str());
}

/** A finite number under `key` (default when absent); garbage or NaN is an error. */
inline double readDouble(const mrpt::config::CConfigFileBase& c, const std::string& s,
                         const std::string& key, double def)
{
    const std::string v = c.read_string_first_word(s, key, "");
    if (v.empty()) return def;
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    requireKey(end && *end == '\0' && std::isfinite(x), s, key, v, "not a finite number");
    return x;
}
/** An angle stored in radians, written in the INI in degrees under `key`. */
inline double readDegrees(const mrpt::config::CConfigFileBase& c, const std::string& s,
                          const std::string& key, double radians)
{
    return mrpt::DEG2RAD(readDouble(c, s, key, mrpt::RAD2DEG(radians)));
}
/** A non-negative integer under `key`. */
inline unsigned readUnsigned(const mrpt::config::CConfigFileBase& c, const std::string& s,
                             const std::string& key, unsigned def)
{
    const std::string v = c.read_string_first_word(s, key, "");
    if (v.empty()) return def;
    char* end = nullptr;
    const long long x = std::strtoll(v.c_str(), &end, 10);
    requireKey(end && *end == '\0' && x >= 0 && x <= 0x7fffffff, s, key, v,
               "not a non-negative integer");
    return static_cast<unsigned>(x);
}
/** true/false (also 1/0, yes/no) under `key`. */
inline bool readBool(const mrpt::config::CConfigFileBase& c, const std::string& s,
                     const std::string& key, bool def)
{
    const std::string v = c.read_string_first_word(s, key, "");
    if (v.empty()) return def;
    if (v == "true" || v == "1" || v == "yes" || v == "TRUE" || v == "True") return true;
    if (v == "false" || v == "0" || v == "no" || v == "FALSE" || v == "False") return false;
    requireKey(false, s, key, v, "not a boolean (true or false)");
    return def;
}
/** An enum by name under `key`; an unknown name is an error listing the valid ones. */
template <typename E>
E readEnum(const mrpt::config::CConfigFileBase& c, const std::string& s, const std::string& key,
           E def)
{
    const std::string v = c.read_string_first_word(s, key, "");
    if (v.empty()) return def;
    E out = def;
    if (mrpt::typemeta::TEnumType<E>::getBimap().inverse(v, out)) return out;
    std::string valid;
    for (const auto& kv : mrpt::typemeta::TEnumType<E>::getBimap().m_v2k)
        valid += (valid.empty() ? "" : " | ") + kv.first;
    requireKey(false, s, key, v, "unknown value (valid: " + valid + ")");
    return def;
}
/** The shortest decimal text that reads back as exactly `x`. */
inline std::string shortest(double x)
{
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof(buf), x);
    return std::string(buf, r.ptr);
}
/** A value written with a comment, under an explicit key. */
template <typename T>
void writeKey(mrpt::config::CConfigFileBase& c, const std::string& s, const std::string& key,
              const T& value, const std::string& comment)
{
    if constexpr (std::is_floating_point_v<T>)
        c.write(s, key, shortest(value), mrpt::config::MRPT_SAVE_NAME_PADDING(),
                mrpt::config::MRPT_SAVE_VALUE_PADDING(), comment);
    else
        c.write(s, key, value, mrpt::config::MRPT_SAVE_NAME_PADDING(),
                mrpt::config::MRPT_SAVE_VALUE_PADDING(), comment);
}

inline void writeDegrees(mrpt::config::CConfigFileBase& c, const std::string& s,
                         const std::string& key, double radians, const std::string& comment)
{
    writeKey(c, s, key, mrpt::RAD2DEG(radians), comment);
}

/** One INI key of an options struct O, declared once: how it is read (and checked right
 * after reading), how its value is checked (also for a struct filled in code: checkAll()) and
 * how it is written with its comment. Build it with option() or degreesOption(); keep the
 * declarations of a struct in one table. */
template <typename O>
struct Option
{
    std::function<void(O&, const mrpt::config::CConfigFileBase&, const std::string&)> read;
    std::function<void(const O&, mrpt::config::CConfigFileBase&, const std::string&)> write;
    std::function<void(const O&, const std::string&)> check = [](const O&, const std::string&) {};
};

/** No check on a value. */
struct Always
{
    template <typename T>
    bool operator()(const T&) const
    {
        return true;
    }
};

/** `get` (a pointer to a member, or a generic lambda returning a reference into the struct) as
 * one callable on const and non-const structs. */
template <typename Get>
auto accessor(Get get)
{
    return [get](auto& o) -> auto&
    {
        if constexpr (std::is_member_object_pointer_v<Get>)
            return o.*get;
        else
            return get(o);
    };
}

/** The range checks most keys share (with option()'s `ok`). */
inline constexpr auto positive = [](double v) { return v > 0; };
inline constexpr auto nonNegative = [](double v) { return v >= 0; };
inline constexpr auto atLeastOne = [](unsigned v) { return v >= 1; };

/** The key `key` of the value `get(o)` (a generic lambda returning a reference into the
 * struct, or a pointer to a member) read with the reader of its type (enum, bool, unsigned,
 * string, double), checked with `ok(value)` (else the error says `why`), written with `doc`. */
template <typename O, typename Get, typename Check = Always>
Option<O> option(const char* key, Get get, const char* doc, Check ok = {}, const char* why = "")
{
    const auto ref = accessor(get);
    Option<O> out;
    out.check = [=](const O& o, const std::string& s)
    {
        const auto& v = ref(o);
        requireKey(ok(v), s, key, v, why);
    };
    out.read = [=](O& o, const mrpt::config::CConfigFileBase& c, const std::string& s)
    {
        auto& v = ref(o);
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_enum_v<T>)
            v = readEnum(c, s, key, v);
        else if constexpr (std::is_same_v<T, bool>)
            v = readBool(c, s, key, v);
        else if constexpr (std::is_same_v<T, unsigned>)
            v = readUnsigned(c, s, key, v);
        else if constexpr (std::is_same_v<T, std::string>)
            v = c.read_string(s, key, v);
        else
            v = readDouble(c, s, key, v);
        requireKey(ok(v), s, key, v, why);
    };
    out.write = [=](const O& o, mrpt::config::CConfigFileBase& c, const std::string& s)
    {
        const auto& v = ref(o);
        // MRPT's parser reads "key = // comment" as the value "// comment": an empty string
        // goes without its comment.
        if constexpr (std::is_same_v<std::decay_t<decltype(v)>, std::string>)
            if (v.empty()) return c.write(s, key, v);
        writeKey(c, s, key, v, doc);
    };
    return out;
}

/** An angle kept in radians, in degrees in the INI; `ok` and the error see degrees. */
template <typename O, typename Get, typename Check = Always>
Option<O> degreesOption(const char* key, Get get, const char* doc, Check ok = {},
                        const char* why = "")
{
    const auto ref = accessor(get);
    Option<O> out;
    out.check = [=](const O& o, const std::string& s)
    {
        const double deg = mrpt::RAD2DEG(ref(o));
        requireKey(ok(deg), s, key, deg, why);
    };
    out.read = [=](O& o, const mrpt::config::CConfigFileBase& c, const std::string& s)
    {
        double& v = ref(o);
        v = readDegrees(c, s, key, v);
        requireKey(ok(mrpt::RAD2DEG(v)), s, key, mrpt::RAD2DEG(v), why);
    };
    out.write = [=](const O& o, mrpt::config::CConfigFileBase& c, const std::string& s)
    { writeDegrees(c, s, key, ref(o), doc); };
    return out;
}

/** Reads (and checks) or writes the keys `all` declares, of `o`, in section `s`. */
template <typename O>
void readAll(const std::vector<detail::Option<O>>& all, O& o,
             const mrpt::config::CConfigFileBase& c, const std::string& s)
{
    for (const auto& d : all) d.read(o, c, s);
}
/** Checks the value of every key `all` declares, of `o` (filled in code or read), as reading
 * it from section `s` would. */
template <typename O>
void checkAll(const std::vector<detail::Option<O>>& all, const O& o, const std::string& s)
{
    for (const auto& d : all) d.check(o, s);
}
template <typename O>
void writeAll(const std::vector<detail::Option<O>>& all, const O& o,
              mrpt::config::CConfigFileBase& c, const std::string& s)
{
    for (const auto& d : all) d.write(o, c, s);
}

/** One "Section.key value" setting (as compare's `set` and run's --set take them); false
 * when `item` is not exactly two words with a dotted first one. */
inline bool parseSetting(const std::string& item, std::array<std::string, 3>& out)
{
    std::istringstream ss(item);
    std::string target, value, extra;
    ss >> target >> value;
    if (ss >> extra || value.empty()) return false;
    const size_t dot = target.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 >= target.size()) return false;
    out = {target.substr(0, dot), target.substr(dot + 1), value};
    return true;
}

/** Every key of `section` in `ini` must be one that `saved` (the options written out) has. */
inline void rejectUnknownKeys(const mrpt::config::CConfigFileBase& ini,
                              const mrpt::config::CConfigFileBase& saved,
                              const std::string& section, const std::string& hint)
{
    std::vector<std::string> known, given;
    saved.getAllKeys(section, known);
    ini.getAllKeys(section, given);
    const std::set<std::string> knownSet(known.begin(), known.end());
    for (const auto& k : given)
        if (!knownSet.count(k))
            throw std::invalid_argument("INI [" + section + "] " + k + ": unknown key (" + hint +
                                        ")");
}

}  // namespace acslam::detail

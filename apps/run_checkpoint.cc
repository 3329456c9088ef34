#include "run_checkpoint.h"

#include "checkpoint_file.h"

#include <cctype>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sphcast/common/input_error.h>
#include <sstream>

namespace sphcast
{
  namespace run_checkpoint
  {
    namespace
    {
      /// deal.II's JSON output spells every character of a name other than
      /// a letter or digit as '_' and two hexadecimal digits.
      std::string
      demangle(const std::string &s)
      {
        std::string out;
        for (std::size_t i = 0; i < s.size(); ++i)
          if (s[i] == '_' && i + 2 < s.size() &&
              std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
              std::isxdigit(static_cast<unsigned char>(s[i + 2])))
            {
              out +=
                static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
              i += 2;
            }
          else
            out += s[i];
        return out;
      }

      /// "Section/Name" -> value of every entry of a deal.II JSON listing.
      void
      flatten(const nlohmann::json               &node,
              const std::string                  &path,
              std::map<std::string, std::string> &entries)
      {
        if (node.is_object() && node.contains("value") &&
            node["value"].is_string())
          {
            entries[path] = node["value"].get<std::string>();
            return;
          }
        if (node.is_object())
          for (const auto &[key, child] : node.items())
            flatten(child,
                    path.empty() ? demangle(key) : path + "/" + demangle(key),
                    entries);
        else if (node.is_string())
          entries[path] = node.get<std::string>();
      }

      std::map<std::string, std::string>
      entries_of(const std::string &text)
      {
        std::map<std::string, std::string> entries;
        flatten(nlohmann::json::parse(text), "", entries);
        return entries;
      }

      /// Parameters a restart may change: where and how often it writes,
      /// and how long it runs.
      bool
      free_to_change(const std::string &name)
      {
        return name.rfind("Output/", 0) == 0 || name == "Time/End time";
      }
    } // namespace

    std::string
    directory_in(const std::string &output_directory)
    {
      return (std::filesystem::path(output_directory) / "checkpoint").string();
    }

    std::string
    file_in(const std::string &output_directory)
    {
      return (std::filesystem::path(directory_in(output_directory)) /
              "checkpoint.h5")
        .string();
    }

    std::string
    find(const std::string &restart)
    {
      namespace fs = std::filesystem;
      const fs::path p(restart);
      for (const fs::path &candidate :
           {p / "checkpoint" / "checkpoint.h5", p / "checkpoint.h5", p})
        if (fs::is_regular_file(candidate))
          return candidate.string();
      throw InputError("command line",
                       "--restart " + restart,
                       "holds no checkpoint",
                       "a run's output directory with checkpoint/"
                       "checkpoint.h5 (see Output/Checkpoint interval)");
    }

    std::string
    run_directory_of(const std::string &checkpoint_file)
    {
      namespace fs          = std::filesystem;
      const fs::path folder = fs::path(checkpoint_file).parent_path();
      if (folder.filename() == "checkpoint")
        return folder.parent_path().empty() ? std::string(".") :
                                              folder.parent_path().string();
      return folder.empty() ? std::string(".") : folder.string();
    }

    std::string
    parameter_text(const dealii::ParameterHandler &prm)
    {
      std::ostringstream out;
      prm.print_parameters(out, dealii::ParameterHandler::ShortJSON);
      return out.str();
    }

    void
    check_same_physics(const std::string              &saved_parameter_text,
                       const dealii::ParameterHandler &prm,
                       const std::string              &case_file,
                       const std::string              &checkpoint_file)
    {
      const auto        saved = entries_of(saved_parameter_text);
      const auto        now   = entries_of(parameter_text(prm));
      const std::string why =
        "differs from the case of the checkpoint " + checkpoint_file;
      for (const auto &[name, value] : saved)
        {
          if (free_to_change(name))
            continue;
          const auto it = now.find(name);
          if (it == now.end())
            throw InputError(case_file,
                             name,
                             "is not a parameter of this version, but the "
                             "checkpoint's case set it",
                             "the sphcast version that wrote " +
                               checkpoint_file);
          if (it->second != value)
            throw InputError(case_file,
                             name,
                             "= " + it->second + " " + why +
                               " (a restart continues the same physics)",
                             value + " as there, or a fresh run");
        }
      for (const auto &[name, value] : now)
        if (!free_to_change(name) && saved.find(name) == saved.end())
          throw InputError(case_file,
                           name,
                           "is unknown to the checkpoint's case",
                           "the sphcast version that wrote " + checkpoint_file);
    }

    std::string
    read(const std::string              &restart,
         const dealii::ParameterHandler &prm,
         const std::string              &case_file,
         StateArchive                   &state)
    {
      const std::string file = find(restart);
      try
        {
          state = read_state_file(file);
          if (!state.contains("run/format") ||
              state.text("run/format") != format)
            throw std::runtime_error("not a checkpoint of sphcast run");
        }
      catch (const std::runtime_error &e)
        {
          throw InputError("command line",
                           "--restart " + restart,
                           "cannot read " + file + ": " + e.what(),
                           "a checkpoint written by sphcast run");
        }
      check_same_physics(state.text("run/parameters"), prm, case_file, file);
      return file;
    }
  } // namespace run_checkpoint
} // namespace sphcast

// The demo's index.html: demo_report.html (one template, embedded at build time) filled
// with the run's tables.
#pragma once

#include <map>
#include <string>

#include "fapkit/pipeline/analyze.h"
#include "fapkit/pipeline/demo.h"

namespace fapkit::pipeline {

std::string demo_report_html(const DemoOptions& options, const DemoSummary& summary,
                             const AnalyzeSummary& analysis, double alpha);

// {{name}} replaced by values.at(name); {{#name}} … {{/name}} kept when sections.at(name)
// is true, dropped otherwise. Throws std::out_of_range on a name it is not given.
std::string fill_template(std::string text, const std::map<std::string, std::string>& values,
                          const std::map<std::string, bool>& sections);

}  // namespace fapkit::pipeline

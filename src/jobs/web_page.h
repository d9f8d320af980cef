#pragma once
// jobs: a head's web page (`headclone web`): a folder with index.html, the page's scripts, the
// head's glb (as head.glb) and the three.js files the page imports, copied from the npm package
// in web/ (no CDN at run time). Served by any local http server, it shows the head with orbit
// controls, a slider per morph target and the glb's clips (docs/web.md).

#include <string>
#include <utility>
#include <vector>

#include "core/status.h"

namespace headclone {

/// The folder of the page's sources and of three.js (web/node_modules/three, `npm ci` in web/):
/// $HEADCLONE_WEB_VIEWER if set, else the installed copy (share/headclone/web beside the
/// executable's bin/), else the source tree's web/ (core/data_folder.h).
std::string DefaultWebViewerFolder();

struct WebPageOptions {
  std::string viewer_folder = DefaultWebViewerFolder();
  Status Check() const;
};

/// What a page is made of: {file in the viewer folder, where it goes in the page folder}.
extern const std::vector<std::pair<std::string, std::string>> kWebPageFiles;

struct WebPageSummary {
  std::string glb;                         ///< the glb the page shows
  std::vector<std::string> morph_targets;  ///< its target names (a slider each)
  std::vector<std::string> clips;          ///< its animation names
  std::vector<std::string> files;          ///< the page's files, relative to its folder
};

/// The glb that HEAD names: a .glb file itself; a folder's animation.glb (`animate`'s output: the
/// head with its clip) or else its head.glb (`photos`, `demo`, `scan`). An input error when there
/// is none.
Status FindHeadGlb(const std::string& head, std::string* glb);

/// Reads `glb` (an input error when it is unreadable) and writes the page into `folder` (created
/// when missing; files of the page's names are replaced, others stay). Everything is written into
/// a hidden folder inside it first and moved into place, index.html last, so that a failure
/// leaves no new file (and a folder this call created goes again). An input error naming what to
/// run when three.js or the page's sources are missing; an invalid argument when `folder` is the
/// glb's own folder (the page's head.glb would replace a head folder's files).
Status WriteWebPage(const std::string& glb, const std::string& folder,
                    const WebPageOptions& options, WebPageSummary* summary);

}  // namespace headclone

#include "compiler/sema/scope.h"

#include <string>
#include <unordered_map>

#include "compiler/sema/types.h"
#include "ir/features.h"

namespace huddle::sema {
namespace {

using diag::DiagKind;

// Adds the declarations of one file to `list`/`index`. A declaration whose name the prelude
// declared replaces it in place; one whose name this same file declared before is reported and
// left out. `Decl` is ast::Predicate, ast::Role or ast::Play (all have `name`).
template <class Decl>
void declare_all(const std::vector<Decl>& decls, std::string_view what,
                 std::vector<const Decl*>& list,
                 std::unordered_map<std::string_view, std::int32_t>& index,
                 diag::Diagnostics& diagnostics) {
  // The first declaration of each name in this file, to tell a repeat from a replacement.
  std::unordered_map<std::string_view, const Decl*> first_here;
  first_here.reserve(decls.size());
  for (const Decl& decl : decls) {
    const std::string_view name = decl.name.text;
    const auto [earlier, is_new] = first_here.try_emplace(name, &decl);
    if (!is_new) {
      diag::Diagnostic& d = diagnostics.report(DiagKind::DuplicateDeclaration, decl.name.range,
                                               {std::string(what), decl.name.text});
      diag::Diagnostics::add_note(d, DiagKind::FirstDeclaredHere, earlier->second->name.range,
                                  {decl.name.text});
      continue;
    }
    const auto [slot, added] = index.try_emplace(name, static_cast<std::int32_t>(list.size()));
    if (added) {
      list.push_back(&decl);
    } else {
      list[static_cast<std::size_t>(slot->second)] = &decl;  // replaces the prelude's
    }
  }
}

// predicateDecl : PREDICATE NAME ASSIGN expr predicateOption*  (its NAME only)
void check_predicate_names(const ast::Playbook& file, diag::Diagnostics& diagnostics) {
  for (const ast::Predicate& predicate : file.predicates) {
    if (is_builtin_name(predicate.name.text)) {
      diagnostics.report(DiagKind::BuiltinNameDeclared, predicate.name.range,
                         {predicate.name.text});
    }
  }
}

}  // namespace

bool is_builtin_name(std::string_view name) {
  return ir::find_feature(name) != nullptr || ir::find_possession(name) != nullptr ||
         find_function(name) != nullptr || is_object(name);
}

// playbook : declaration* EOF  (the PLAY, PREDICATE and ROLE declarations of both files)
Scope collect_declarations(const ast::Playbook& prelude, const ast::Playbook& playbook,
                           bool report_no_plays, diag::Diagnostics& diagnostics) {
  Scope scope;
  scope.predicate_index.reserve(prelude.predicates.size() + playbook.predicates.size());
  scope.role_index.reserve(prelude.roles.size() + playbook.roles.size());
  scope.play_index.reserve(playbook.plays.size());

  for (const ast::Playbook* file : {&prelude, &playbook}) {
    check_predicate_names(*file, diagnostics);
    declare_all(file->predicates, "predicate", scope.predicates, scope.predicate_index,
                diagnostics);
    declare_all(file->roles, "role", scope.roles, scope.role_index, diagnostics);
  }
  declare_all(playbook.plays, "play", scope.plays, scope.play_index, diagnostics);

  if (playbook.plays.empty() && report_no_plays) {
    // A file-level diagnostic: no line to point at, only the file.
    diag::SourceRange whole_file;
    whole_file.file = playbook.file;
    diagnostics.report(DiagKind::NoPlays, whole_file);
  }
  return scope;
}

}  // namespace huddle::sema

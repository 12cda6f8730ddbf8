#include "widgets/contact_choice_text.h"

#include <QCoreApplication>

#include "physics/contact_optimizer.h"

namespace hoi {

namespace {
QString tr(const char* text) { return QCoreApplication::translate("ContactChoice", text); }
}  // namespace

QString contactChoiceHtml(const FrameResult& r, const ContactOptimizerOptions& options, int only_finger) {
  if (!r.physics_active) return QString();
  if (r.required_force_n.isZero() && r.required_torque_nm.isZero())
    return tr("<br>Why each contact: this results file holds no required wrench (written before it was saved); "
              "re-run or re-solve the frame.");
  std::array<TipContactCandidate, kFingerCount> candidates;
  for (int f = 0; f < kFingerCount; ++f) candidates[f] = r.tips[f].candidate;
  ObjectDynamics dynamics;
  dynamics.required_force = r.required_force_n;
  dynamics.required_torque = r.required_torque_nm;
  dynamics.centre_of_mass = r.centre_of_mass_m;
  std::vector<SupportContact> supports;
  for (const SupportResult& s : r.supports) supports.push_back(s.contact);
  const std::array<TipChoice, kFingerCount> choices = explainContactChoice(candidates, dynamics, options, supports);
  QString html = tr("<br><b>Why each contact</b> (Eq. 5 at the solution and with the tip left out, the tuning "
                    "panel's weights): E_f + E_m is the wrench left unexplained, E_reg + E_tac the forces' cost, "
                    "E_smo the tips' moves");
  html += "<table border=1 cellspacing=0 cellpadding=2><tr><th>tip</th><th>E_f+E_m</th><th>E_reg+E_tac</th><th>E_smo</th>"
          "<th>E total</th><th>left out: E_f+E_m</th><th>E_smo</th><th>E total</th><th>leaving it out costs</th><th>so</th></tr>";
  const auto wrench = [](const ContactEnergies& e) { return e.force + e.torque; };
  const auto forces = [](const ContactEnergies& e) { return e.regularization + e.tactile; };
  for (int f = 0; f < kFingerCount; ++f) {
    if (only_finger >= 0 && f != only_finger) continue;
    const TipChoice& c = choices[f];
    const double scale = 1e-3 * (1.0 + c.with_tip.total());
    const QString verdict = c.cost() > scale    ? tr("needed")
                            : c.cost() < -scale ? tr("kept by the local solve, though better without")
                                                : tr("not needed");
    html += QString("<tr><td>%1</td><td>%2</td><td>%3</td><td>%4</td><td>%5</td><td>%6</td><td>%7</td><td>%8</td>"
                    "<td>%9</td><td>%10</td></tr>")
                .arg(QString::fromStdString(fingerNames()[f]))
                .arg(wrench(c.with_tip), 0, 'g', 3).arg(forces(c.with_tip), 0, 'g', 3).arg(c.with_tip.smooth, 0, 'g', 3)
                .arg(c.with_tip.total(), 0, 'g', 3).arg(wrench(c.without_tip), 0, 'g', 3)
                .arg(c.without_tip.smooth, 0, 'g', 3).arg(c.without_tip.total(), 0, 'g', 3).arg(c.cost(), 0, 'g', 3)
                .arg(verdict);
  }
  return html + "</table>";
}

}  // namespace hoi

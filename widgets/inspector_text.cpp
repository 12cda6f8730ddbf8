#include "widgets/inspector_text.h"

#include <QObject>

#include "physics/friction_cone.h"
#include "pipeline/frame_result.h"
#include "widgets/contact_choice_text.h"

namespace hoi {

QString inspectorHtml(const FrameResult& r, const InspectorInputs& in) {
  QString html = QString("<b>%1</b>%4, frame %2, physics %3%5<br>").arg(QString::fromStdString(in.mode))
                     .arg(r.index).arg(r.physics_active ? QObject::tr("on") : QObject::tr("off"))
                     .arg(in.re_solved ? QObject::tr(" (re-solved with the tuning panel's parameters)") : QString())
                     .arg(QString(r.object_lost ? QObject::tr(", <b>object lost</b> (the tracker kept its last pose)") : QString()) +
                          (r.hand_lost ? QObject::tr(", <b>hand not seen</b> (the tracker kept its last pose)") : QString()) +
                          (r.lost && !r.hand_lost && !r.object_lost
                               ? QObject::tr(", <b>hand lost</b> (its fit explains %1 % of the hand points, %2 % of the model lacks depth)")
                                     .arg(100.0 * r.hand_explained_ratio, 0, 'f', 0)
                                     .arg(100.0 * r.hand_unsupported_ratio, 0, 'f', 0)
                               : QString()) +
                          (r.recovered ? QObject::tr(", <b>recovered</b> by the automatic start") : QString()));
  html += QString("energies: force %1, torque %2, reg %3, tactile %4, smooth %5<br>")
              .arg(r.energies.force, 0, 'g', 3).arg(r.energies.torque, 0, 'g', 3)
              .arg(r.energies.regularization, 0, 'g', 3).arg(r.energies.tactile, 0, 'g', 3)
              .arg(r.energies.smooth, 0, 'g', 3);
  html += QString("residual force %1 N, torque %2 N m<br>").arg(r.residual_force_n.norm(), 0, 'f', 4)
              .arg(r.residual_torque_nm.norm(), 0, 'f', 5);
  html += "<table border=1 cellspacing=0 cellpadding=2><tr><th>tip</th><th>d before mm</th><th>d~ mm</th><th>final mm</th>"
          "<th>F_N N</th><th>|F| N</th><th>cone margin</th><th>confidence</th><th>points</th><th>slide</th><th>contact</th></tr>";
  const double mu = in.friction_mu;
  for (int f = 0; f < kFingerCount; ++f) {
    if (in.only_finger >= 0 && f != in.only_finger) continue;
    const TipResult& t = r.tips[f];
    html += QString("<tr><td>%1</td><td>%2</td><td>%3</td><td>%4</td><td>%5</td><td>%6</td><td>%7</td><td>%8</td><td>%9</td>"
                    "<td>%10</td><td>%11</td></tr>")
                .arg(QString::fromStdString(fingerNames()[f]))
                .arg(1000 * t.candidate.distance_m, 0, 'f', 1).arg(1000 * t.optimized.distance_after_m, 0, 'f', 1)
                .arg(1000 * t.final_distance_m, 0, 'f', 1).arg(t.optimized.normal_force_n, 0, 'f', 3)
                .arg(t.optimized.force.norm(), 0, 'f', 3)
                .arg(frictionConeMargin(t.optimized.force, t.candidate.push_normal, mu), 0, 'f', 3)
                .arg(t.confidence.confidence, 0, 'f', 2).arg(t.confidence.supporting_points)
                .arg(slideBranchName(t.slide.branch)).arg(t.in_contact ? QObject::tr("yes") : QObject::tr("no"));
  }
  html += "</table>";
  if (!r.supports.empty()) {
    double push_n = 0.0;
    for (const SupportResult& support : r.supports) push_n += support.optimized.normal_force_n;
    html += QObject::tr("the table: %1 support contacts push %2 N against gravity (weight %3 N)<br>")
                .arg(static_cast<int>(r.supports.size()))
                .arg(push_n, 0, 'f', 3)
                .arg(in.object_mass_kg * in.gravity_m_s2, 0, 'f', 3);
  }
  html += contactChoiceHtml(r, in.optimizer, in.only_finger);
  if (in.only_finger >= 0) html += QObject::tr("<br>(picked in 3D; click empty space in the 3D view to show all five)");
  return html;
}

}  // namespace hoi

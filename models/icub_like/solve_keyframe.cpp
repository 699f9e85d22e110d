#include <mujoco/mujoco.h>
#include <cstdio>
#include <cmath>
mjModel*m;mjData*d;int ls,rs,jl[6],jr[6];
const char* ln[6]={"l_hip_pitch","l_hip_roll","l_hip_yaw","l_knee","l_ankle_pitch","l_ankle_roll"};
const char* rn[6]={"r_hip_pitch","r_hip_roll","r_hip_yaw","r_knee","r_ankle_pitch","r_ankle_roll"};
double px,pz;
// returns com x - sole mid x after setting pelvis so that soles at x=0,z=0
void setq(double a,double b){
  mj_resetDataKeyframe(m,d,0);
  for(int s=0;s<2;s++){int*j=s?jr:jl; d->qpos[m->jnt_qposadr[j[0]]]=a; d->qpos[m->jnt_qposadr[j[3]]]=-b; d->qpos[m->jnt_qposadr[j[4]]]=b-a;}
  d->qpos[0]=0;d->qpos[1]=0;d->qpos[2]=1;d->qpos[3]=1;d->qpos[4]=d->qpos[5]=d->qpos[6]=0;
  mj_kinematics(m,d);
  double sx=0.5*(d->site_xpos[3*ls]+d->site_xpos[3*rs]), sz=0.5*(d->site_xpos[3*ls+2]+d->site_xpos[3*rs+2]);
  d->qpos[0]=-sx; d->qpos[2]=1-sz; px=d->qpos[0]; pz=d->qpos[2];
  mj_forward(m,d);
}
double comx(double a,double b){setq(a,b);return d->subtree_com[3];}
double solve_a(double b){double a=0.3*b;for(int it=0;it<50;it++){double f=comx(a,b),h=1e-6;double df=(comx(a+h,b)-f)/h;a-=f/df;if(fabs(f)<1e-12)break;}return a;}
// Solves the walk_ready keyframe of icub_like.xml: upright pelvis and torso, feet flat with the sole
// centres at (0, +-0.075, 0), CoM above their midpoint at the height given (m).
// Build: g++ -O2 solve_keyframe.cpp -o /tmp/solve_keyframe -lmujoco
// Run:   /tmp/solve_keyframe icub_like.xml 0.53   (then copy the numbers into generate.py: KEY)
int main(int argc,char**argv){char err[1000];m=mj_loadXML(argv[1],0,err,1000);if(!m){puts(err);return 1;}d=mj_makeData(m);
ls=mj_name2id(m,mjOBJ_SITE,"l_sole");rs=mj_name2id(m,mjOBJ_SITE,"r_sole");
for(int i=0;i<6;i++){jl[i]=mj_name2id(m,mjOBJ_JOINT,ln[i]);jr[i]=mj_name2id(m,mjOBJ_JOINT,rn[i]);}
double target=atof(argv[2]);
double lo=0.01,hi=2.0;
for(int it=0;it<80;it++){double b=0.5*(lo+hi);double a=solve_a(b);setq(a,b);double z=d->subtree_com[5];if(z>target)lo=b;else hi=b;}
double b=0.5*(lo+hi),a=solve_a(b);setq(a,b);
printf("knee_bend %.9f hip %.9f ankle %.9f pelvis %.9f %.9f\n",b,a,b-a,px,pz);
printf("com %.9f %.9f %.9f  soles %f %f %f / %f %f %f\n",d->subtree_com[3],d->subtree_com[4],d->subtree_com[5],
 d->site_xpos[3*ls],d->site_xpos[3*ls+1],d->site_xpos[3*ls+2],d->site_xpos[3*rs],d->site_xpos[3*rs+1],d->site_xpos[3*rs+2]);
printf("deg: hip %.2f knee %.2f ankle %.2f\n",a*180/M_PI,-b*180/M_PI,(b-a)*180/M_PI);
}
